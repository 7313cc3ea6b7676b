#pragma once
// A layout designed before the capture (markerlab-cli design): candidate sites on the actor's
// neutral scan, a simulated capture of a performance at them, the choice of at most N face
// markers by the greedy search and by PFA, head markers on rigid sites, and the expected weight
// error in sample and on weights the choice did not see. docs/layout-design.md.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/animation/scans.h"
#include "core/animation/weight_solver.h"
#include "core/capture/layout.h"
#include "core/design/candidates.h"
#include "core/design/landmarks.h"
#include "core/util/progress.h"

namespace markerlab {

// Which selector's set becomes the layout: the one with the lower held-out error, or the one
// asked for (--selector). Both run and are reported either way.
enum class DesignSelector { BestHeldOut, Greedy, Pfa };

struct DesignOptions {
  CandidateOptions candidates;
  int maxFaceMarkers = 36;
  double noiseMm = 0.2;           // Gaussian noise per coordinate of every simulated marker
  std::uint64_t seed = 1;         // the noise and the built-in mix
  SolverMode solver = SolverMode::Bounded;
  int screenFrames = 300;         // frames the greedy search judges its candidates on
  int builtinCombinations = 400;  // random sparse mixes of the built-in performance
  int randomDraws = 100;  // random paired layouts of the design's size from the same candidates
  int threads = 0;
  DesignSelector selector = DesignSelector::BestHeldOut;
  bool pfa = true;        // run PFA beside greedy
  int pfaRestarts = 1000;  // the poster's k-means runs per k
  // Greedy's set of every count up to the budget with its errors (the desktop tool's slider);
  // one held-out simulation per count.
  bool everyCount = false;
};

struct DesignInput {
  const Scans* scans = nullptr;
  // The performance the choice is made on (frames x shapes, in scans' shape order); nullopt:
  // the built-in mix.
  std::optional<Eigen::MatrixXd> weights;
  // Weights the choice does not see, for the held-out error; nullopt: the built-in mix (drawn
  // with another seed when the choice was made on the built-in mix too).
  std::optional<Eigen::MatrixXd> heldOutWeights;
  // Markers the layout starts from (--keep): its face markers (each with a vertex) stay and
  // the design adds to them; its head markers stay.
  const Layout* keep = nullptr;
  // The actor's own layout: its head markers are kept when it has some (else rigid sites are
  // proposed). Its face markers play no part.
  const Layout* actorLayout = nullptr;
  // Candidates from a layout's face markers (with vertices) instead of the scan: the best
  // subset of a hand-placed layout under the same simulation.
  const Layout* candidatesFrom = nullptr;
};

struct DesignedMarker {
  std::string name;
  MarkerRole role = MarkerRole::Face;
  std::string mirror;
  std::optional<int> vertex;
  Eigen::Vector3d positionMm = Eigen::Vector3d::Zero();  // on the neutral scan
  std::string side;      // "L", "R", "" (midline); head markers by the side they sit on
  LandmarkPlace landmark;
  bool kept = false;     // from --keep or the actor's layout
  int number = 0;        // 1.. on the picture and in the table
};

// One selector's set of face sites and what it is expected to give.
struct DesignedSet {
  std::vector<int> vertices;  // the face sites, in the order the errors simulated them
  double mse = 0.0;           // in sample: on the capture the choice was made on
  double mseHeldout = 0.0;    // on the held-out weights, another noise draw
  std::vector<double> shapeRmseHeldout;  // per shape, scans' order
  // The layout's markers with this set (LayoutDesign::markers' order and names).
  std::vector<DesignedMarker> markers;
};

struct SelectorDesign {
  std::string selector;  // "greedy", "pfa"
  DesignedSet set;
  int k = 0, q = 0;      // PFA: the k of its stable set, the principal components kept
  double seconds = 0.0;  // wall clock, for `bench`
};

struct LayoutDesign {
  std::vector<DesignedMarker> markers;  // head markers first, then face markers top to bottom
  CandidateSites candidates;            // empty faceVertices with candidatesFrom
  std::vector<Landmark> landmarks;
  int candidateSites = 0, candidateUnits = 0, unitsAfterThinning = 0;
  int framesChosenOn = 0, framesHeldOut = 0;
  bool builtinChoice = true;            // the choice was made on the built-in mix
  double mse = 0.0;                     // in sample: on the capture it was chosen on
  double mseHeldout = 0.0;              // on the held-out weights, another noise draw
  std::vector<double> shapeRmseHeldout;  // per shape, scans' order
  double closedFormMse = 0.0;           // the unconstrained solve's expected MSE of the set
  // Every selector that ran (greedy first), and the one the markers are: its set's errors are
  // mse and mseHeldout above.
  std::vector<SelectorDesign> selectors;
  std::string selector;
  bool selectorAsked = false;  // --selector, rather than the lower held-out error
  // With DesignOptions::everyCount: greedy's set of each count (fewest first, the last greedy's
  // choice), each judged as the choice is.
  std::vector<DesignedSet> greedySequence;
  // The chance band (as analyze's): random unit layouts of the candidates with the design's
  // number of face markers (kept ones included), on the capture the choice was made on, every
  // n-th frame as the search saw it; the percentile is the share of them below the design.
  int randomDraws = 0;
  double randomMedianMse = 0.0, randomP10Mse = 0.0, randomPercentile = 0.0;
  // Wall-clock seconds per stage, for `bench` (never written to a file: output must not
  // depend on timing).
  struct Timings {
    double candidates = 0.0, choice = 0.0, heldOut = 0.0, pfa = 0.0;
  } timings;
  std::vector<int> faceVertices() const;
};

// Throws InputError for input that cannot be designed on (no shapes, weights of the wrong
// width, a kept marker without a vertex or outside the scan, fewer than 4 head sites).
LayoutDesign designLayout(const DesignInput& input, const DesignOptions& options,
                          const Progress* progress = nullptr);

// The layout file's view of a design (formats.md, "Designed layouts": vertex and position
// are written by io/).
Layout toLayout(const LayoutDesign& design);

// The weight error of the face markers at `vertices` under a simulation of `weights` (frames
// x shapes): the same judge the design uses, for comparing any layout with a designed one.
double simulatedMse(const Scans& scans, const std::vector<int>& vertices,
                    const Eigen::MatrixXd& weights, double noiseMm, std::uint64_t seed,
                    SolverMode solver);

// The noise seed of the held-out simulation of a design made with `seed`: another draw than
// the choice's.
std::uint64_t heldOutNoiseSeed(std::uint64_t seed);

}  // namespace markerlab
