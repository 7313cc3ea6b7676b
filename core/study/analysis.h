#pragma once
// One analysis of a study, actor by actor: stabilise, build the basis, solve the weights with
// all markers, run the PFA sweep, evaluate the most stable set of every k, choose the best.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/animation/basis.h"
#include "core/evaluation/evaluation.h"
#include "core/capture/marker_data.h"
#include "core/selection/greedy.h"
#include "core/selection/pfa.h"
#include "core/util/progress.h"
#include "core/study/study.h"
#include "core/animation/take_weights.h"
#include "core/animation/weight_solver.h"

namespace markerlab {

// A layout to put on the curves beside the selectors (`analyze --compare`).
struct LayoutToCompare {
  std::string source;                   // its file, as given
  std::vector<std::string> faceMarkers;  // the names of its face markers
};

struct AnalysisParameters {
  PfaOptions pfa;          // restarts, seed, threads, k range, |A| variant
  double variance = 0.98;  // PCA: the poster's 98 %
  SolverMode solver = SolverMode::Bounded;
  int maxGapFrames = 30;  // gaps up to this long are interpolated for the PCA input
  BasisWindow basisWindow;
  BestSetRule bestRule;

  // The selectors beside the poster's PFA, on the same curve (docs/algorithm.md, section 7).
  // The defaults here are the poster's analysis alone; toolDefaults() adds the selectors.
  bool greedy = false;      // chosen by the evaluation's own error
  int randomDraws = 0;      // random unit layouts per marker count (0: no chance band)
  GreedyOptions greedyOptions;
  // Frames the greedy search and the random band see per actor (every n-th frame); the errors
  // reported for the selected sets are always over every frame.
  int screenFrames = 300;
  // Sets too small for the unconstrained screen are screened by the bounded solve on every
  // n-th of the screen's frames.
  int smallSetScreenStride = 4;
  int randomFrames = 60;  // the chance band's errors: every n-th frame, about this many
  // Blocked folds over time within every take for the held-out error (1: in-sample only).
  int folds = 1;
  // One greedy sequence for all actors on the mean of their errors (core/study/consensus.h).
  bool consensus = false;

  std::vector<LayoutToCompare> compare;  // scored on every actor like the selectors' sets

  // What `analyze` and the desktop tool run: PFA, greedy and 100 random layouts per count,
  // 2 folds, and the best set by held-out RMSE <= 0.05 over all selectors.
  static AnalysisParameters toolDefaults();
};

struct TakeSummary {
  std::string source;
  int frames = 0;
  double rateHz = 0.0;
  int framesSkipped = 0;  // fewer than 3 valid head markers: not stabilised, not used
  double headResidualRmsMm = 0.0;
  double headResidualMaxMm = 0.0;
  std::vector<GapReport> gaps;              // per layout marker
  std::vector<std::string> ignoredMarkers;  // in the take, not in the layout
  std::optional<double> truthRmse;
};

struct SweepPoint {
  int k = 0;
  std::vector<int> faceMarkers;   // indices into the actor's face-marker list, ascending
  double error = 0.0;             // weight MSE, or reconstruction error in mm
  std::vector<double> frequency;  // per face marker: fraction of restarts selecting it
  int stableRestart = 0;
  int kMeansNotConverged = 0;
};

enum class ErrorMetric { WeightMse, ReconstructionMm };

// One set of a selector at one marker count, judged like every other.
struct SelectedSet {
  int k = 0;                      // PFA's k; 0 for other selectors
  std::vector<int> faceMarkers;   // ascending indices into the actor's face markers
  double error = 0.0;             // over every frame (weight MSE, or mm)
  std::optional<double> errorHeldout;  // the selector's error on frames it never saw
  std::vector<double> shapeRmse;  // per basis shape: RMSE of its weight (empty for mm)
};

// The chance band at one marker count: errors of random unit layouts.
struct RandomBandPoint {
  int count = 0;  // face markers
  int draws = 0;
  double median = 0.0, p10 = 0.0, p90 = 0.0;
};

// A compared layout as scored on one actor (core/study/layout_score).
struct ComparedLayout {
  std::string source;
  SelectedSet set;
  double randomPercentile = 0.0;  // % of random layouts of its size with a lower error
  int randomDraws = 0;
};

struct Recommendation {
  std::string selector;  // "pfa" or "greedy"
  SelectedSet set;
  std::string rule;
  double threshold = 0.0;   // the rmse rule's limit
  bool thresholdMet = true;
};

struct ActorAnalysis {
  std::string name;
  std::vector<std::string> faceMarkerNames;  // layout order
  std::vector<int> faceMarkerLayoutIndex;    // where each face marker is in the layout
  std::vector<std::string> headMarkerNames;
  ErrorMetric metric = ErrorMetric::WeightMse;
  int framesUsed = 0;        // complete frames (after gap filling) in the PCA
  int framesIncomplete = 0;  // stabilised frames left out of the PCA for gaps
  int samplesFilled = 0;     // gap samples interpolated for the PCA
  int q = 0;
  double explainedVariance = 0.0;
  std::optional<double> truthRmse;  // over all takes with truth
  std::vector<TakeSummary> takes;
  std::optional<TakeSummary> basisTake;
  std::vector<SweepPoint> sweep;
  bool sweepComplete = false;
  int best = -1;  // index into sweep
  std::string bestRule;
  bool bestThresholdMet = true;
  int solverNotConverged = 0;  // frames whose bounded solve hit the iteration cap

  // Every selector's sets on one curve, by selector name ("pfa", "greedy"), and the band.
  std::vector<std::pair<std::string, std::vector<SelectedSet>>> selections;
  std::vector<RandomBandPoint> randomBand;
  int randomFrameStride = 1;   // the band's errors are over every n-th frame
  int screenFrameStride = 1;   // the greedy search saw every n-th frame
  int folds = 1;
  std::optional<Recommendation> recommended;  // the best set over all selectors
  std::vector<ComparedLayout> compared;       // the parameters' layouts, scored
  // Per fold, greedy's sets chosen on that fold's training frames, with their errors there, for
  // the consensus's held-out error; not written to results.json.
  std::vector<std::vector<SelectedSet>> greedyFoldSets;
  // Read back from results.json: the shape order of its shape_rmse entries.
  std::vector<std::string> savedShapeNames;
  const std::vector<SelectedSet>* selection(const std::string& selector) const;

  // Wall-clock seconds per stage, for `bench` (never written to results.json: results must
  // not depend on timing).
  struct Timings {
    double preparation = 0.0, pfa = 0.0, evaluation = 0.0, greedy = 0.0, random = 0.0,
           folds = 0.0;
    long long kMeansRuns = 0;
  } timings;

  // For views and exports: the basis, and the weights of every take with all face markers.
  std::optional<MocapBasis> basis;
  std::vector<Eigen::MatrixXd> referenceWeights;  // per take: frames x shapes, NaN if skipped
  // Per take: stabilised face-marker displacements from the basis neutral (frames x 3 * face
  // markers, NaN gaps) and which frames were used, so that a view can solve any other set.
  std::vector<FrameMatrix> displacementsMm;
  std::vector<std::vector<char>> frameUsed;
};

struct StudyAnalysis {
  AnalysisParameters parameters;
  std::vector<ActorAnalysis> actors;
};

// The reference head pose stabilisation maps every frame onto (3 x head.size(), one column
// per head marker; `positions` in layout order, `head` layout indices). With preferredFrame
// >= 0 (the basis take's neutral frame: the neutral face defines the head frame) that frame
// when it has 3 or more valid head markers, else the first later frame that has; with
// preferredFrame < 0 (a plain capture) the first frame in which every head marker is valid
// (formats.md), else the first with 3. A head marker missing in the chosen frame is brought
// in from the nearest frame that has it, by a rigid fit on the markers the two share, so that
// it can take part in stabilising the frames where it is seen. Throws InputError (naming
// `what`) when no frame has 3 valid head markers.
Eigen::Matrix3Xd referenceHead(const FrameMatrix& positions, const std::vector<int>& head,
                               int preferredFrame, const std::string& what);

// Throws InputError for data that cannot be analysed, Cancelled when progress is cancelled.
ActorAnalysis analyzeActor(const Actor& actor, const AnalysisParameters& parameters,
                           const Progress* progress = nullptr, double progressStart = 0.0,
                           double progressSpan = 1.0);

// The same analysis of an actor handed over: each take's face markers are stabilised over its
// own marker positions, in their buffer, which then holds just the face (a take of 1M frames of
// 72 markers holds 1.6 GiB, its stabilised face 1.5), so the actor's takes come back with no
// frames. The rest of the actor is left as
// it was, and the result is the one above, field by field. For callers that do not need the
// raw takes after the analysis (the CLI); the desktop tool keeps its study.
ActorAnalysis analyzeActor(Actor&& actor, const AnalysisParameters& parameters,
                           const Progress* progress = nullptr, double progressStart = 0.0,
                           double progressSpan = 1.0);

// The stages before PFA only: stabilisation, the basis, the complete set's weights, the take
// summaries (no PCA, no sweep). What a view needs to show results read back from a file.
ActorAnalysis prepareActor(const Actor& actor, const AnalysisParameters& parameters,
                           const Progress* progress = nullptr);

StudyAnalysis analyzeStudy(const Study& study, const AnalysisParameters& parameters,
                           const Progress* progress = nullptr);
// Every actor as analyzeActor(Actor&&) analyses it: the study comes back with takes of no
// frames (its layouts, scans and basis takes as they were).
StudyAnalysis analyzeStudy(Study&& study, const AnalysisParameters& parameters,
                           const Progress* progress = nullptr);

// The actors of a study one at a time, for studies whose takes do not fit in memory together:
// `load(a, progress)` gives actor a of `actorCount` just before its analysis (reporting to
// `progress`, at the actor's place on the bar), which takes it over as
// analyzeActor(Actor&&) does, and what only views read of an analysed actor goes after it (its
// displacements, weights and used frames per frame), so one actor's frames are held at a time.
// The results are otherwise analyzeStudy's, field by field. Not with the consensus, whose
// search reads every actor's frames at once (InputError).
StudyAnalysis analyzeActorsInTurn(std::size_t actorCount,
                                  const std::function<Actor(std::size_t, const Progress*)>& load,
                                  const AnalysisParameters& parameters,
                                  const Progress* progress = nullptr);

}  // namespace markerlab
