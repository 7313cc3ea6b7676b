#include "core/study/analysis.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numeric>

#include "core/util/error.h"
#include "core/evaluation/set_error.h"
#include "core/evaluation/unconstrained_screen.h"
#include "core/study/consensus.h"
#include "core/study/detail/pca_input.h"
#include "core/study/detail/selector_runs.h"
#include "core/study/layout_score.h"
#include "core/util/parallel.h"
#include "core/selection/pca.h"
#include "core/capture/stabilizer.h"

namespace markerlab {

Eigen::Matrix3Xd referenceHead(const FrameMatrix& positions, const std::vector<int>& head,
                               int preferredFrame, const std::string& what) {
  const int frames = static_cast<int>(positions.rows());
  auto validCount = [&](int f) {
    int n = 0;
    for (int m : head) n += sampleValid(positions, f, m);
    return n;
  };
  int frame = -1;
  if (preferredFrame >= 0 && preferredFrame < frames && validCount(preferredFrame) >= 3)
    frame = preferredFrame;
  // No preferred frame (a plain capture): formats.md's reference, the first frame in which
  // every head marker is valid.
  for (int f = 0; preferredFrame < 0 && frame < 0 && f < frames; ++f)
    if (validCount(f) == static_cast<int>(head.size())) frame = f;
  for (int f = std::max(0, preferredFrame); frame < 0 && f < frames; ++f)
    if (validCount(f) >= 3) frame = f;
  if (frame < 0)
    throw InputError(what +
                     ": no frame has 3 valid head markers, so there is no reference "
                     "head pose for stabilisation");
  Eigen::Matrix3Xd reference = markerColumns(positions, frame, head);
  for (std::size_t h = 0; h < head.size(); ++h) {
    if (reference.col(static_cast<int>(h)).allFinite()) continue;
    for (int offset = 1; offset < frames; ++offset) {
      bool found = false;
      for (int f : {frame - offset, frame + offset}) {
        if (f < 0 || f >= frames || !sampleValid(positions, f, head[h])) continue;
        std::vector<int> shared;
        for (std::size_t o = 0; o < head.size(); ++o)
          if (o != h && reference.col(static_cast<int>(o)).allFinite() &&
              sampleValid(positions, f, head[o]))
            shared.push_back(static_cast<int>(o));
        if (shared.size() < 3) continue;
        Eigen::Matrix3Xd from(3, shared.size()), to(3, shared.size());
        for (std::size_t i = 0; i < shared.size(); ++i) {
          from.col(static_cast<int>(i)) = positions.block<1, 3>(f, 3 * head[shared[i]]).transpose();
          to.col(static_cast<int>(i)) = reference.col(shared[i]);
        }
        reference.col(static_cast<int>(h)) =
            fitRigid(from, to).apply(positions.block<1, 3>(f, 3 * head[h]).transpose());
        found = true;
        break;
      }
      if (found) break;
    }
  }
  return reference;
}

namespace {

struct PreparedTake {
  StabilisedTake stabilised;  // positionsMm moved to `face`
  FrameMatrix face;           // stabilised face markers, gaps NaN
  TakeSummary summary;
};

// The take's markers picked by layout index (`markers`), as indices into the take.
std::vector<int> inTake(const std::vector<int>& layoutInTake, const std::vector<int>& markers) {
  std::vector<int> out;
  out.reserve(markers.size());
  for (int m : markers) out.push_back(layoutInTake[m]);
  return out;
}

// Stabilises straight from the take's own columns: re-ordering the whole take to the layout
// first would copy (and fault in) every marker of every frame only to pick the head and face
// markers out of it again. The numbers are those of the layout-ordered copy: the same samples
// in the same order. With `handedOver` (the take's own positions, which the caller owns and
// gives up) the face is stabilised over them in place and the take is left without frames.
PreparedTake prepareTake(const Take& take, const Layout& layout, const std::vector<int>& head,
                         const std::vector<int>& face, const Eigen::Matrix3Xd& reference,
                         int threads, FrameMatrix* handedOver = nullptr) {
  PreparedTake p;
  const std::vector<int> columns = layoutMarkersInTake(take, layout, &p.summary.ignoredMarkers);
  const std::vector<GapReport> gaps = gapReport(take.positionsMm);
  for (int m : columns) p.summary.gaps.push_back(gaps[m]);
  p.summary.source = take.source;
  p.summary.frames = take.frameCount();
  p.summary.rateHz = take.rateHz;
  if (handedOver) {
    const Eigen::Index takeColumns = handedOver->cols();
    p.stabilised = stabiliseInPlace(*handedOver, inTake(columns, head), reference,
                                    inTake(columns, face), threads);
    handedOver->resize(0, takeColumns);
  } else {
    p.stabilised = stabilise(take.positionsMm, inTake(columns, head), reference,
                             inTake(columns, face), threads);
  }
  p.face = std::move(p.stabilised.positionsMm);
  p.summary.framesSkipped = p.stabilised.framesSkipped;
  p.summary.headResidualRmsMm = p.stabilised.headResidualRmsMm;
  p.summary.headResidualMaxMm = p.stabilised.headResidualMaxMm;
  return p;
}

// The truth's column of every basis shape; throws InputError for a shape it lacks.
std::vector<int> truthColumns(const WeightTable& truth, const std::vector<std::string>& shapes,
                              const std::string& take) {
  std::vector<int> column(shapes.size());
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    column[s] = truth.shapeIndex(shapes[s]);
    if (column[s] < 0)
      throw InputError("truth of take " + take + " has no column for shape '" + shapes[s] + "'");
  }
  return column;
}

// Truth weights re-ordered to the basis shapes and aligned to the take's frames.
Eigen::MatrixXd alignedTruth(const WeightTable& truth, const std::vector<std::string>& shapes,
                             int frames, const std::string& take) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(frames, static_cast<int>(shapes.size()),
                                                  std::numeric_limits<double>::quiet_NaN());
  const std::vector<int> column = truthColumns(truth, shapes, take);
  for (std::size_t r = 0; r < truth.frames.size(); ++r) {
    const int f = truth.frames[r];
    if (f < 0 || f >= frames) continue;
    for (std::size_t s = 0; s < shapes.size(); ++s)
      out(f, static_cast<int>(s)) = truth.values(static_cast<int>(r), column[s]);
  }
  return out;
}

struct PreparedActor {
  ActorAnalysis out;
  std::vector<PreparedTake> takes;
  std::optional<WeightSolver> solver;  // of actors with scans
};

// The displacements of every take from the basis's neutral, its face block taken over (the
// same numbers as a difference into a new matrix: one subtraction per sample).
void displacementsInPlace(PreparedActor& prepared, int threads) {
  ActorAnalysis& out = prepared.out;
  parallelFor(0, static_cast<int>(prepared.takes.size()), threads, [&](int t) {
    FrameMatrix& face = prepared.takes[t].face;
    face.rowwise() -= out.basis->neutralMm.transpose();
    out.displacementsMm[t] = std::move(face);
  });
}

// Everything before PCA: stabilise every take, build the basis. Shared by the analysis and by
// views of results read back from results.json, which take the displacements from the basis's
// neutral now (`displacementsNow`); the analysis turns the face blocks into them after PCA
// (displacementsInPlace), so that the samples it reads in place and the displacements are not
// held at once. Then (solveReference) the complete set's weights. `handedOver`: the actor's
// own takes, which the caller gives up (stabilised in place, left without frames).
PreparedActor prepareStages(const Actor& actor, const AnalysisParameters& parameters,
                            const std::function<void(const std::string&, double)>& report,
                            bool displacementsNow, std::vector<Take>* handedOver = nullptr) {
  validateActor(actor);
  PreparedActor prepared;
  ActorAnalysis& out = prepared.out;
  std::vector<PreparedTake>& takes = prepared.takes;
  std::optional<WeightSolver>& solver = prepared.solver;
  report("stabilising", 0.0);
  const Layout& layout = actor.layout;
  const std::vector<int> head = layout.headMarkers();
  const std::vector<int> face = layout.faceMarkers();

  out.name = actor.name;
  out.faceMarkerLayoutIndex = face;
  for (int m : face) out.faceMarkerNames.push_back(layout.markers[m].name);
  for (int m : head) out.headMarkerNames.push_back(layout.markers[m].name);
  out.metric = actor.isPlainCapture() ? ErrorMetric::ReconstructionMm : ErrorMetric::WeightMse;

  // One reference pose for all takes of the actor, so that every take and the basis share
  // one head frame.
  const int threads = parameters.pfa.threads;
  const Take& referenceTake = actor.isPlainCapture() ? actor.takes.front() : *actor.basisTake;
  const Eigen::Matrix3Xd reference = referenceHead(
      referenceTake.positionsMm, inTake(layoutMarkersInTake(referenceTake, layout), head),
      actor.isPlainCapture() ? -1 : actor.basis->neutralFrame,
      (actor.isPlainCapture() ? "take " : "basis take ") + referenceTake.source);

  // Frames are stabilised in parallel within each take (the takes one after the other).
  for (std::size_t t = 0; t < actor.takes.size(); ++t)
    takes.push_back(prepareTake(actor.takes[t], layout, head, face, reference, threads,
                                handedOver ? &(*handedOver)[t].positionsMm : nullptr));

  // The basis and the displacements from its neutral, which every set's weights are solved from.
  if (!actor.isPlainCapture()) {
    report("building the basis", 0.04);
    PreparedTake basisTake = prepareTake(*actor.basisTake, layout, head, face, reference, threads);
    try {
      out.basis = buildBasis(basisTake.face, actor.basisTake->rateHz, actor.basis->neutralFrame,
                             actor.basis->shapeFrames, parameters.basisWindow, out.faceMarkerNames);
    } catch (const InputError& e) {
      throw InputError("actor '" + actor.name + "': " + e.what());
    }
    out.basisTake = basisTake.summary;
    solver.emplace(out.basis->shapesMm, parameters.solver);
    // A truth without a column for a shape is refused now, before the hours of the analysis.
    for (std::size_t t = 0; t < takes.size() && t < actor.truth.size(); ++t)
      if (actor.truth[t])
        truthColumns(*actor.truth[t], out.basis->shapeNames, takes[t].summary.source);
    out.displacementsMm.resize(takes.size());
    out.frameUsed.resize(takes.size());
    parallelFor(0, static_cast<int>(takes.size()), threads, [&](int t) {
      // A frame without a single valid face marker has no weights to compare: it is left out
      // like a frame that could not be stabilised, not counted as a perfect match.
      std::vector<char>& valid = takes[t].stabilised.frameValid;
      for (int f = 0; f < takes[t].face.rows(); ++f)
        if (valid[f] && !takes[t].face.row(f).array().isFinite().any()) valid[f] = 0;
      out.frameUsed[t] = valid;
    });
    if (displacementsNow) displacementsInPlace(prepared, threads);
  }

  return prepared;
}

// The complete set's weights, the reference the MSE is measured against (actors with scans),
// and how they compare with the truth where the study has it. Apart from the preparation so
// that the analysis can run it after PCA, when the PCA samples are gone: at 1M frames the
// samples, the displacements and these weights are 3.3 GiB together.
void solveReference(PreparedActor& prepared, const Actor& actor, int threads) {
  if (!prepared.solver) return;
  ActorAnalysis& out = prepared.out;
  const std::vector<PreparedTake>& takes = prepared.takes;
  std::vector<int> all(out.faceMarkerNames.size());
  std::iota(all.begin(), all.end(), 0);
  // Each take's solve is its own (a SetWeightSolver per call, warm-started frame after frame
  // within the take), so the takes can be solved in parallel.
  const std::size_t solvedTakes = takes.size();
  out.referenceWeights.resize(solvedTakes);
  std::vector<int> notConverged(solvedTakes, 0);
  parallelFor(0, static_cast<int>(solvedTakes), threads, [&](int t) {
    out.referenceWeights[t] = solveTakeWeights(*prepared.solver, out.displacementsMm[t],
                                               out.frameUsed[t], all, &notConverged[t]);
  });
  for (int n : notConverged) out.solverNotConverged += n;
  // Ground truth, where the study has it (test data): how well the complete set does, summed
  // in the storage order of the difference.
  double squared = 0.0;
  long count = 0;
  for (std::size_t t = 0; t < takes.size(); ++t) {
    if (t >= actor.truth.size() || !actor.truth[t]) continue;
    const Eigen::MatrixXd truth = alignedTruth(*actor.truth[t], out.basis->shapeNames,
                                               takes[t].summary.frames, takes[t].summary.source);
    const Eigen::MatrixXd& weights = out.referenceWeights[t];
    double takeSquared = 0.0;
    long takeCount = 0;
    for (Eigen::Index i = 0; i < truth.size(); ++i) {
      const double d = weights.data()[i] - truth.data()[i];
      if (std::isfinite(d)) takeSquared += d * d, ++takeCount;
    }
    if (takeCount) prepared.takes[t].summary.truthRmse = std::sqrt(takeSquared / takeCount);
    squared += takeSquared;
    count += takeCount;
  }
  if (count) out.truthRmse = std::sqrt(squared / count);
}

}  // namespace

ActorAnalysis prepareActor(const Actor& actor, const AnalysisParameters& parameters,
                           const Progress* progress) {
  PreparedActor prepared = prepareStages(
      actor, parameters,
      [&](const std::string& stage, double) {
        if (!progress) return;
        progress->throwIfCancelled();
        progress->report("actor " + actor.name + ": " + stage, 0.0);
      },
      true);
  solveReference(prepared, actor, parameters.pfa.threads);
  for (const auto& t : prepared.takes) prepared.out.takes.push_back(t.summary);
  return std::move(prepared.out);
}

namespace {

using detail::PcaInput;

// The PCA input, read in place from the stabilised face blocks.
PcaInput pcaInput(const std::vector<PreparedTake>& takes, int maxGapFrames, ActorAnalysis& out) {
  std::vector<const FrameMatrix*> faces;
  std::vector<std::vector<char>> frameValid;
  for (const PreparedTake& t : takes) {
    faces.push_back(&t.face);
    frameValid.push_back(t.stabilised.frameValid);
  }
  PcaInput input = detail::pcaInputOf(faces, frameValid, maxGapFrames);
  out.samplesFilled += input.samplesFilled;
  out.framesIncomplete += input.framesIncomplete;
  return input;
}

// PCA, then the PFA sweep over k.
// `rows` (when given): only those samples (a fold's training frames).
PfaSweep pfaSweepOf(const PcaInput& samples, const FeatureGroups& groups,
                    const AnalysisParameters& parameters, const std::string& actor,
                    const Progress* progress, double start, double span, PcaResult* pcaOut,
                    const std::vector<Eigen::Index>* rows = nullptr) {
  const Eigen::Index frames =
      rows ? static_cast<Eigen::Index>(rows->size()) : samples.sampleCount();
  if (frames < 2)
    throw InputError("actor '" + actor + "': only " + std::to_string(frames) +
                     " frames are complete after gap filling; PCA needs at least 2");
  PcaResult pca = detail::principalComponentsOf(samples, parameters.variance, rows);
  // Its steps named after the actor, as every other stage of the actor is.
  std::optional<Progress> part;
  if (progress) part.emplace(progress, start, span, "actor " + actor + ": ");
  PfaSweep sweep = runPfa(pca.components, groups, parameters.pfa, part ? &*part : nullptr, 0.0, 1.0);
  if (pcaOut) *pcaOut = std::move(pca);
  return sweep;
}

// The face markers of a PFA step's stable groups, ascending.
std::vector<int> stableMarkers(const PfaStep& step, const detail::SelectionUnits& units) {
  return units.faceMarkersOf(step.stableGroups);
}

// The PFA entries of the selections: every distinct stable set once, at its first k.
std::vector<SelectedSet> pfaSelections(const ActorAnalysis& out,
                                       const std::map<std::vector<int>, int>& distinct,
                                       const std::vector<SetError>& setErrors, bool weights) {
  std::vector<SelectedSet> sets;
  std::vector<bool> seen(setErrors.size(), false);
  for (const SweepPoint& p : out.sweep) {
    const int s = distinct.at(p.faceMarkers);
    if (seen[s]) continue;
    seen[s] = true;
    SelectedSet set;
    set.k = p.k;
    set.faceMarkers = p.faceMarkers;
    set.error = p.error;
    if (weights) set.shapeRmse = setErrors[s].shapeRmse();
    sets.push_back(std::move(set));
  }
  return sets;
}

std::vector<SelectedSet>* findSelection(ActorAnalysis& out, const std::string& selector) {
  for (auto& [name, sets] : out.selections)
    if (name == selector) return &sets;
  return nullptr;
}

// PCA and PFA of each fold's training frames, for the held-out error: before the evaluation,
// which needs the displacements that the samples' face blocks become.
std::vector<PfaSweep> foldPfaSweeps(const ActorAnalysis& out, const PcaInput& input,
                                    const FeatureGroups& groups,
                                    const AnalysisParameters& parameters,
                                    const std::function<void(const std::string&)>& report) {
  std::vector<PfaSweep> sweeps;
  const int folds = parameters.folds;
  for (int fold = 0; fold < folds; ++fold) {
    report("fold " + std::to_string(fold + 1) + ": PFA on its training frames");
    const FrameSelection training = detail::trainingFrames(out.frameUsed, fold, folds);
    // The training samples, read in place (a copy would be half the take).
    std::vector<Eigen::Index> rows;
    for (std::size_t r = 0; r < input.origin.size(); ++r)
      if (training[input.origin[r].first][input.origin[r].second])
        rows.push_back(static_cast<Eigen::Index>(r));
    sweeps.push_back(
        pfaSweepOf(input, groups, parameters, out.name, nullptr, 0.0, 1.0, nullptr, &rows));
  }
  return sweeps;
}

// The held-out error of PFA and greedy: per fold the selector runs on the training frames
// only (PCA and PFA, whose sweeps `pfaFoldSweeps` are, or greedy's search), its set of each
// count is judged on the held-out frames, and the errors are averaged over the folds.
void heldOutErrors(ActorAnalysis& out, const std::vector<PfaSweep>& pfaFoldSweeps,
                   const detail::SelectionUnits& units, const detail::SetJudge& judge,
                   const AnalysisParameters& parameters, const Progress* progress,
                   const std::function<void(const std::string&, double)>& report,
                   double progressStart, double progressSpan, const std::string& actor) {
  const int folds = parameters.folds;
  std::vector<SelectedSet>* pfa = findSelection(out, "pfa");
  std::vector<SelectedSet>* greedy = findSelection(out, "greedy");
  std::vector<double> pfaSum(pfa ? pfa->size() : 0, 0.0), greedySum(greedy ? greedy->size() : 0, 0.0);
  std::vector<int> pfaFolds(pfaSum.size(), 0), greedyFolds(greedySum.size(), 0);
  const int face = static_cast<int>(out.faceMarkerNames.size());
  for (int fold = 0; fold < folds; ++fold) {
    const FrameSelection heldOut = detail::heldOutFrames(out.frameUsed, fold, folds);
    const FrameSelection training = detail::trainingFrames(out.frameUsed, fold, folds);
    const double within = static_cast<double>(fold) / folds;
    if (pfa) {
      report("fold " + std::to_string(fold + 1) + ": PFA's sets on its held-out frames", within);
      const PfaSweep& sweep = pfaFoldSweeps[static_cast<std::size_t>(fold)];
      // The fold's set at each k of the whole-data curve; past its sweep's end the complete set.
      std::vector<std::vector<int>> sets;
      for (const SelectedSet& s : *pfa) {
        std::vector<int> markers(face);
        std::iota(markers.begin(), markers.end(), 0);
        for (const PfaStep& step : sweep.steps)
          if (step.k == s.k) markers = stableMarkers(step, units);
        sets.push_back(std::move(markers));
      }
      const std::vector<SetError> e =
          detail::judgeSets(judge, sets, &heldOut, parameters.pfa.threads, progress);
      for (std::size_t i = 0; i < e.size(); ++i)
        if (std::isfinite(e[i].mse())) pfaSum[i] += e[i].mse(), ++pfaFolds[i];
    }
    if (greedy) {
      report("fold " + std::to_string(fold + 1) + ": greedy on its training frames",
             within + 0.5 / folds);
      const FrameSelection screen =
          everyNthFrame(training, strideForFrames(training, parameters.screenFrames));
      const std::vector<SelectedSet> foldSets =
          [&] {
            // The fold's search reports within the second half of the fold's share.
            std::optional<Progress> part;
            if (progress)
              part.emplace(progress, progressStart + progressSpan * (fold + 0.5) / folds,
                           progressSpan * 0.5 / folds,
                           "actor " + actor + ": fold " + std::to_string(fold + 1) + ": ");
            return detail::runGreedy(judge, units, &training, &screen, parameters,
                                     part ? &*part : nullptr);
          }();
      std::vector<std::vector<int>> sets;
      for (const SelectedSet& s : foldSets) sets.push_back(s.faceMarkers);
      out.greedyFoldSets.push_back(foldSets);
      const std::vector<SetError> e =
          detail::judgeSets(judge, sets, &heldOut, parameters.pfa.threads, progress);
      for (std::size_t i = 0; i < e.size() && i < greedySum.size(); ++i)
        if (std::isfinite(e[i].mse())) greedySum[i] += e[i].mse(), ++greedyFolds[i];
    }
  }
  for (std::size_t i = 0; i < pfaSum.size(); ++i)
    if (pfaFolds[i] == folds) (*pfa)[i].errorHeldout = pfaSum[i] / folds;
  for (std::size_t i = 0; i < greedySum.size(); ++i)
    if (greedyFolds[i] == folds) (*greedy)[i].errorHeldout = greedySum[i] / folds;
}

}  // namespace

AnalysisParameters AnalysisParameters::toolDefaults() {
  AnalysisParameters p;
  p.greedy = true;
  p.randomDraws = 100;
  p.folds = 2;
  p.bestRule.kind = BestSetRuleKind::Rmse;
  return p;
}

const std::vector<SelectedSet>* ActorAnalysis::selection(const std::string& selector) const {
  for (const auto& [which, sets] : selections)
    if (which == selector) return &sets;
  return nullptr;
}

namespace {

ActorAnalysis analyzeActorTakes(const Actor& actor, const AnalysisParameters& parameters,
                                const Progress* progress, double progressStart, double progressSpan,
                                std::vector<Take>* handedOver) {
  auto report = [&](const std::string& stage, double within) {
    if (!progress) return;
    progress->throwIfCancelled();
    progress->report("actor " + actor.name + ": " + stage, progressStart + progressSpan * within);
  };
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
  };
  const auto started = Clock::now();
  PreparedActor prepared = prepareStages(actor, parameters, report, false, handedOver);
  ActorAnalysis& out = prepared.out;
  std::vector<PreparedTake>& takes = prepared.takes;
  const std::optional<WeightSolver>& solver = prepared.solver;
  const Layout& layout = actor.layout;
  const int faceCount = static_cast<int>(layout.faceMarkers().size());
  const bool weights = out.metric == ErrorMetric::WeightMse;

  report("PCA", 0.08);
  PcaInput input = pcaInput(takes, parameters.maxGapFrames, out);
  out.framesUsed = static_cast<int>(input.sampleCount());
  const detail::SelectionUnits units = detail::selectionUnits(layout);
  const FeatureGroups featureGroups = featureGroupsOfMarkers(units.markers, faceCount);

  out.timings.preparation = seconds(started);
  const auto pfaStarted = Clock::now();
  PcaResult pca;
  const PfaSweep sweep = pfaSweepOf(input, featureGroups, parameters, actor.name, progress,
                                    progressStart + progressSpan * 0.1, progressSpan * 0.35, &pca);
  out.q = pca.q;
  out.explainedVariance = pca.explainedVariance;
  out.timings.pfa = seconds(pfaStarted);
  // The folds' PCA reads the samples too, so it runs now; its time is the folds'.
  const auto foldPfaStarted = Clock::now();
  std::vector<PfaSweep> pfaFoldSweeps;
  if (weights && parameters.folds >= 2)
    pfaFoldSweeps = foldPfaSweeps(out, input, featureGroups, parameters,
                                  [&](const std::string& stage) { report(stage, 0.45); });
  const double foldPfaSeconds = seconds(foldPfaStarted);
  // Then the face blocks become the displacements, and the samples read from them are gone;
  // a plain capture's reconstruction error reads the samples as one matrix instead.
  FrameMatrix completeFace;
  if (weights) {
    input = PcaInput();
    displacementsInPlace(prepared, parameters.pfa.threads);
  } else {
    std::vector<FrameMatrix> faces;
    for (PreparedTake& t : takes) faces.push_back(std::move(t.face));
    completeFace = detail::samplesMatrix(input, std::move(faces));
    input = PcaInput();
  }
  const auto referenceStarted = Clock::now();
  solveReference(prepared, actor, parameters.pfa.threads);
  out.timings.preparation += seconds(referenceStarted);
  out.timings.kMeansRuns = static_cast<long long>(sweep.steps.size()) * parameters.pfa.restarts;
  out.sweepComplete = sweep.complete;
  for (const PfaStep& step : sweep.steps) {
    SweepPoint p;
    p.k = step.k;
    p.stableRestart = step.stableRestart;
    p.kMeansNotConverged = step.kMeansNotConverged;
    p.frequency.assign(faceCount, 0.0);
    for (std::size_t g = 0; g < units.markers.size(); ++g)
      for (int m : units.markers[g])
        p.frequency[m] = static_cast<double>(step.groupCount[g]) / step.restarts;
    p.faceMarkers = stableMarkers(step, units);
    out.sweep.push_back(std::move(p));
  }

  // How any set is judged: the weights it yields against the complete set's, or for a plain
  // capture how well it predicts every face marker (mm).
  std::optional<SetErrorEvaluator> evaluator;
  if (weights)
    evaluator.emplace(*solver, out.displacementsMm, out.frameUsed, out.referenceWeights);
  // The greedy search's screen: unconstrained solves, an order of magnitude cheaper than the
  // bounded ones, measured against the complete set's unconstrained weights
  // (core/evaluation/unconstrained_screen).
  std::optional<WeightSolver> screenSolver;
  std::vector<Eigen::MatrixXd> screenReference;
  if (weights && parameters.greedy && parameters.solver != SolverMode::Unconstrained) {
    screenSolver.emplace(out.basis->shapesMm, SolverMode::Unconstrained);
    screenReference = completeSetWeights(*screenSolver, out.displacementsMm, out.frameUsed);
  }
  detail::SetJudge judge;
  if (weights) judge.shapes = evaluator->shapeCount();
  if (screenSolver)
    judge.screenOn = [&](const FrameSelection& frames,
                         const std::vector<std::vector<int>>& unitMarkers) {
      return std::make_unique<UnconstrainedScreen>(*screenSolver, out.displacementsMm, frames,
                                                   screenReference, unitMarkers);
    };
  judge.weights = weights;
  if (weights)
    judge.judgeFrom = [&](const std::vector<int>& markers, const FrameSelection* frames,
                          const TakeActiveSets* startFrom, TakeActiveSets* endedOn) {
      return evaluator->evaluate(markers, frames, startFrom, endedOn);
    };
  judge.judge = [&](const std::vector<int>& markers, const FrameSelection* frames) {
    if (weights) return evaluator->evaluate(markers, frames);
    // The complete set predicts itself: 0 by definition, even where too few frames would
    // leave the affine map undetermined.
    SetError e;
    e.count = 1;
    e.squaredSum = static_cast<int>(markers.size()) == faceCount
                       ? 0.0
                       : reconstructionErrorMm(completeFace, markers);
    return e;
  };

  // Evaluate each distinct PFA set once (consecutive k often give the same stable set).
  report("evaluating the sets", 0.45);
  const auto evaluationStarted = Clock::now();
  std::map<std::vector<int>, int> distinct;
  std::vector<std::vector<int>> sets;
  for (const auto& p : out.sweep)
    if (distinct.emplace(p.faceMarkers, static_cast<int>(sets.size())).second)
      sets.push_back(p.faceMarkers);
  const std::vector<SetError> setErrors =
      detail::judgeSets(judge, sets, nullptr, parameters.pfa.threads, progress);
  for (auto& p : out.sweep) p.error = setErrors[distinct.at(p.faceMarkers)].mse();
  const int referenceNotConverged = out.solverNotConverged;  // the complete set's solves
  for (std::size_t s = 0; s < sets.size(); ++s)
    out.solverNotConverged += static_cast<int>(sets[s].size()) == faceCount
                                  ? referenceNotConverged  // its solve is the reference's
                                  : setErrors[s].notConverged;
  out.timings.evaluation = seconds(evaluationStarted);
  out.selections.emplace_back("pfa", pfaSelections(out, distinct, setErrors, weights));

  if (parameters.greedy) {
    report("greedy selection", 0.5);
    const auto greedyStarted = Clock::now();
    out.screenFrameStride = weights ? strideForFrames(out.frameUsed, parameters.screenFrames) : 1;
    const FrameSelection screen = everyNthFrame(out.frameUsed, out.screenFrameStride);
    std::optional<Progress> part;  // the search's steps within this actor's share of the bar
    if (progress)
      part.emplace(progress, progressStart + progressSpan * 0.5, progressSpan * 0.15,
                   "actor " + actor.name + ": ");
    out.selections.emplace_back(
        "greedy", detail::runGreedy(judge, units, nullptr, &screen, parameters,
                                    part ? &*part : nullptr));
    out.timings.greedy = seconds(greedyStarted);
  }
  if (parameters.randomDraws > 0) {
    report("random layouts", 0.65);
    const auto randomStarted = Clock::now();
    std::vector<int> counts;
    for (const auto& [name, selected] : out.selections)
      for (const SelectedSet& s : selected)
        if (static_cast<int>(s.faceMarkers.size()) < faceCount)
          counts.push_back(static_cast<int>(s.faceMarkers.size()));
    std::sort(counts.begin(), counts.end());
    counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
    out.randomFrameStride = weights ? strideForFrames(out.frameUsed, parameters.randomFrames) : 1;
    const FrameSelection frames = everyNthFrame(out.frameUsed, out.randomFrameStride);
    out.randomBand = detail::runRandomBand(judge, units, counts, &frames, parameters, progress);
    out.timings.random = seconds(randomStarted);
  }
  if (weights && parameters.folds >= 2) {
    const auto foldsStarted = Clock::now();
    out.folds = parameters.folds;
    heldOutErrors(
        out, pfaFoldSweeps, units, judge, parameters, progress,
        [&](const std::string& stage, double within) { report(stage, 0.7 + 0.3 * within); },
        progressStart + progressSpan * 0.7, progressSpan * 0.3, actor.name);
    out.timings.folds = foldPfaSeconds + seconds(foldsStarted);
  }

  std::vector<CurvePoint> curve;
  for (const auto& p : out.sweep)
    curve.push_back({static_cast<int>(p.faceMarkers.size()), p.error});
  BestSetRule pfaRule = parameters.bestRule;
  if (pfaRule.kind == BestSetRuleKind::Rmse && !weights) pfaRule.kind = BestSetRuleKind::Knee;
  out.best = chooseBestSet(curve, faceCount, pfaRule, &out.bestThresholdMet);
  out.bestRule = toString(pfaRule.kind);
  out.recommended = detail::recommend(out, parameters);
  if (weights)
    for (const LayoutToCompare& toCompare : parameters.compare) {
      const std::vector<int> set = layoutFaceMarkers(out, toCompare);
      const LayoutScore score = scoreLayout(actor, out, set, parameters, progress);
      out.compared.push_back(
          {toCompare.source, score.set, score.randomPercentile, score.randomDraws});
    }
  for (const auto& t : takes) out.takes.push_back(t.summary);
  report("done", 1.0);
  // Moved: `out` is a reference into `prepared`, and a copy would hold the displacements and
  // the weights twice (1.8 GiB at 1M frames).
  return std::move(prepared.out);
}

}  // namespace

ActorAnalysis analyzeActor(const Actor& actor, const AnalysisParameters& parameters,
                           const Progress* progress, double progressStart, double progressSpan) {
  return analyzeActorTakes(actor, parameters, progress, progressStart, progressSpan, nullptr);
}

ActorAnalysis analyzeActor(Actor&& actor, const AnalysisParameters& parameters,
                           const Progress* progress, double progressStart, double progressSpan) {
  return analyzeActorTakes(actor, parameters, progress, progressStart, progressSpan, &actor.takes);
}

namespace {

// Every one of `actorCount` actors by `analyse`, then the consensus (with `study`, which it
// reads only the actors' layouts of; without it, there is none to run).
template <typename AnalyseActor>
StudyAnalysis analyzeStudyBy(std::size_t actorCount, const Study* study,
                             const AnalysisParameters& parameters, const Progress* progress,
                             const AnalyseActor& analyse) {
  StudyAnalysis out;
  out.parameters = parameters;
  const double span = actorCount == 0 ? 1.0 : 1.0 / actorCount;
  // With --consensus the actors take the first 70 % of the bar, the common search the rest.
  const bool consensus = parameters.consensus && study;
  const double actorsShare = consensus ? 0.7 : 1.0;
  for (std::size_t a = 0; a < actorCount; ++a)
    out.actors.push_back(analyse(a, actorsShare * a * span, actorsShare * span));
  if (consensus) {
    std::optional<Progress> part;
    if (progress) part.emplace(progress, actorsShare, 1.0 - actorsShare, "every actor: ");
    addConsensus(*study, out, parameters, part ? &*part : nullptr);
  }
  return out;
}

}  // namespace

StudyAnalysis analyzeStudy(const Study& study, const AnalysisParameters& parameters,
                           const Progress* progress) {
  return analyzeStudyBy(study.actors.size(), &study, parameters, progress,
                        [&](std::size_t a, double start, double span) {
                          return analyzeActor(study.actors[a], parameters, progress, start, span);
                        });
}

StudyAnalysis analyzeStudy(Study&& study, const AnalysisParameters& parameters,
                           const Progress* progress) {
  return analyzeStudyBy(study.actors.size(), &study, parameters, progress,
                        [&](std::size_t a, double start, double span) {
                          return analyzeActor(std::move(study.actors[a]), parameters, progress,
                                              start, span);
                        });
}

StudyAnalysis analyzeActorsInTurn(std::size_t actorCount,
                                  const std::function<Actor(std::size_t, const Progress*)>& load,
                                  const AnalysisParameters& parameters, const Progress* progress) {
  if (parameters.consensus)
    throw InputError("the consensus reads every actor's frames at once: analyse the study whole");
  return analyzeStudyBy(
      actorCount, nullptr, parameters, progress, [&](std::size_t a, double start, double span) {
        // Its loading reports at the actor's place on the bar, not back at the start.
        std::optional<Progress> loading;
        if (progress) loading.emplace(progress, start, 0.0);
        ActorAnalysis actor =
            analyzeActor(load(a, loading ? &*loading : nullptr), parameters, progress, start, span);
        actor.displacementsMm = {};
        actor.referenceWeights = {};
        actor.frameUsed = {};
        return actor;
      });
}

}  // namespace markerlab
