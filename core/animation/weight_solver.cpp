#include "core/animation/weight_solver.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "core/animation/detail/box_qp.h"
#include "core/animation/detail/cholesky_rows.h"
#include "core/animation/detail/factor_cache.h"
#include "core/animation/detail/solver_kernels.h"
#include "core/util/error.h"

namespace markerlab {

using detail::kFrameBlock;

std::string toString(SolverMode mode) {
  switch (mode) {
    case SolverMode::Unconstrained:
      return "none";
    case SolverMode::NonNegative:
      return "nonneg";
    case SolverMode::Bounded:
      return "bounded";
  }
  return "bounded";
}

SolverMode parseSolverMode(const std::string& text) {
  if (text == "bounded") return SolverMode::Bounded;
  if (text == "nonneg") return SolverMode::NonNegative;
  if (text == "none") return SolverMode::Unconstrained;
  throw InputError("unknown solver '" + text + "' (expected bounded, nonneg or none)");
}

WeightSolver::WeightSolver(Eigen::MatrixXd basisMm, SolverMode mode, double relativeRidge)
    : basis_(std::move(basisMm)), basisRows_(basis_), mode_(mode) {
  const int n = shapeCount();
  const int markers = markerCount();
  markerGram_.resize(markers);
  double trace = 0.0;
  for (int m = 0; m < markers; ++m) {
    const auto rows = basis_.middleRows(3 * m, 3);
    markerGram_[m].noalias() = rows.transpose() * rows;
    trace += markerGram_[m].trace();
  }
  ridge_ = relativeRidge * (n > 0 ? trace / n : 0.0);
  basisFinite_ = basis_.allFinite();
  if (!(ridge_ > 0.0)) ridge_ = relativeRidge;  // a basis of zeros still gets a unique answer
}

double WeightSolver::lowerBound() const {
  return mode_ == SolverMode::Unconstrained ? -std::numeric_limits<double>::infinity() : 0.0;
}
double WeightSolver::upperBound() const {
  return mode_ == SolverMode::Bounded ? 1.0 : std::numeric_limits<double>::infinity();
}

namespace {

std::vector<double> unconstrainedFactorOf(const Eigen::MatrixXd& gram) {
  const int n = static_cast<int>(gram.cols());
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  std::vector<double> factor(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  if (!choleskyRowsOf(gram, all.data(), n, factor.data()))
    throw Error("weight solver: Gram matrix not positive definite");
  return factor;
}

}  // namespace

// What a SetWeightSolver keeps from frame to frame.
struct SetWeightSolver::State {
  State(const WeightSolver& solver, std::vector<int> markers);
  void resetWarmStart();
  void solve(const double* displacementMm, double* weights);
  void solveFrames(const RowMajorMatrix& displacementsMm, const std::vector<char>& frameValid,
                   RowMajorMatrix& weights);
  // Before frame f's bounded solve: its start from startFrom_ (when set); after it: its
  // final active set into endedOn_ (when set).
  void startFrame(int f);
  void endFrame(int f);
  // The system of c_ and gaps_: the Gram, its factor cache and, for mode none, its factor.
  void selectSystem();
  // Weights from c_ and gaps_ (the warm start carried).
  void solveSystem(double* weights);
  // solveFrames' steps: the next kFrameBlock valid frames from f on into the lanes of
  // blockFrames_ (invalid ones come out NaN), returning how many; whether the lanes' frames
  // have the same gaps; the block solved as one system (mode none, same gaps) or frame by
  // frame in order (the warm start goes from each to the next).
  int gatherBlock(const RowMajorMatrix& displacementsMm, const std::vector<char>& frameValid,
                  int& f, RowMajorMatrix& weights);
  bool lanesShareGaps(int lanes) const;
  void takeLaneGaps(int lane);  // into gaps_
  void solveBlockTogether(int lanes, RowMajorMatrix& weights);
  void solveBlockInOrder(int lanes, RowMajorMatrix& weights);

  const WeightSolver& solver_;
  std::vector<int> markers_;
  const Eigen::MatrixXd* system_ = nullptr;
  FreeSetFactorCache* systemCache_ = nullptr;
  const std::vector<double>* systemFactor_ = nullptr;
  // solveFrames' blocks: the basis rows of the set, the frames' values of those rows, their
  // right-hand sides; each lane's frame and its gaps, laneGaps_[laneGapsBegin_[l],
  // laneGapsBegin_[l + 1]).
  std::vector<int> blockRows_;
  std::vector<double> blockFrames_, blockSystems_;
  int frameOfLane_[kFrameBlock] = {};
  int laneGapsBegin_[kFrameBlock + 1] = {};
  std::vector<int> laneGaps_;
  Eigen::MatrixXd gramOfSet_;  // B_S^T B_S + ridge
  // Cholesky of gramOfSet_ for mode none, as choleskyRowsOf leaves it.
  std::vector<double> unconstrainedFactor_;
  // The factors of the free sets seen so far: of gramOfSet_ (frames without gaps), and of h_,
  // the Gram of the frames whose gaps are the markers gapMarkers_ (consecutive frames
  // usually share their gaps). No caches beyond 64 shapes.
  bool cached_ = false;
  FreeSetFactorCache factorCache_, gapFactorCache_;
  std::vector<int> gaps_, gapMarkers_;
  bool gapGramValid_ = false;
  std::vector<double> gapUnconstrainedFactor_;  // of h_, for mode none
  Eigen::MatrixXd h_;
  Eigen::VectorXd c_, w_;
  std::vector<signed char> state_;
  BoxQpSolver qp_;
  const FrameActiveSets* startFrom_ = nullptr;
  FrameActiveSets* endedOn_ = nullptr;
  int nonConverged_ = 0;
  long long iterations_ = 0;
};

SetWeightSolver::State::State(const WeightSolver& solver, std::vector<int> markers)
    : solver_(solver), markers_(std::move(markers)), qp_(solver.shapeCount()) {
  const int n = solver.shapeCount();
  gramOfSet_ = Eigen::MatrixXd::Identity(n, n) * solver.ridge();
  for (int m : markers_) gramOfSet_ += solver.markerGram(m);
  if (solver.mode() == SolverMode::Unconstrained)
    unconstrainedFactor_ = unconstrainedFactorOf(gramOfSet_);
  cached_ = n <= FreeSetFactorCache::kMaxVariables;
  h_.resize(n, n);
  c_.resize(n);
  resetWarmStart();
}

SetWeightSolver::SetWeightSolver(const WeightSolver& solver, std::vector<int> markers)
    : s_(std::make_unique<State>(solver, std::move(markers))) {}

SetWeightSolver::~SetWeightSolver() = default;

void SetWeightSolver::solve(const double* displacementMm, double* weights) {
  s_->solve(displacementMm, weights);
}

void SetWeightSolver::solveFrames(const RowMajorMatrix& displacementsMm,
                                  const std::vector<char>& frameValid, RowMajorMatrix& weights) {
  s_->solveFrames(displacementsMm, frameValid, weights);
}

void SetWeightSolver::solveFrames(const RowMajorMatrix& displacementsMm,
                                  const std::vector<char>& frameValid, RowMajorMatrix& weights,
                                  const FrameActiveSets* startFrom, FrameActiveSets* endedOn) {
  const int n = s_->solver_.shapeCount();
  const Eigen::Index frames = displacementsMm.rows();
  if (startFrom && (startFrom->rows() != frames || startFrom->cols() != n))
    throw Error("weight solver: the active sets to start from are not frames x shapes");
  if (endedOn) endedOn->setZero(frames, n);
  const bool bounded = s_->solver_.mode() != SolverMode::Unconstrained;
  s_->startFrom_ = bounded ? startFrom : nullptr;
  s_->endedOn_ = bounded ? endedOn : nullptr;
  s_->solveFrames(displacementsMm, frameValid, weights);
  s_->startFrom_ = nullptr;
  s_->endedOn_ = nullptr;
}

void SetWeightSolver::resetWarmStart() {
  s_->resetWarmStart();
}

int SetWeightSolver::nonConverged() const {
  return s_->nonConverged_;
}

long long SetWeightSolver::iterations() const {
  return s_->iterations_;
}

const std::vector<int>& SetWeightSolver::markers() const {
  return s_->markers_;
}

const FreeSetFactorCache& SetWeightSolver::factorCache() const {
  return s_->factorCache_;
}

void SetWeightSolver::State::resetWarmStart() {
  const int n = solver_.shapeCount();
  // Start with every weight at its lower bound: the answer of a face at rest.
  w_ = Eigen::VectorXd::Zero(n);
  state_.assign(n, solver_.mode() == SolverMode::Unconstrained ? 0 : -1);
}

void SetWeightSolver::State::startFrame(int f) {
  if (!startFrom_) return;
  const int n = solver_.shapeCount();
  const double lower = solver_.lowerBound(), upper = solver_.upperBound();
  for (int j = 0; j < n; ++j) {
    const signed char s = (*startFrom_)(f, j);
    // A free weight starts at 0, which is inside the box of both bounded modes: the pivoting
    // reads only the bound ones, the active-set fallback starts from its own last pivot.
    state_[j] = s < 0 ? -1 : s > 0 && std::isfinite(upper) ? 1 : 0;
    w_[j] = state_[j] < 0 ? lower : state_[j] > 0 ? upper : 0.0;
  }
}

void SetWeightSolver::State::endFrame(int f) {
  if (!endedOn_) return;
  for (int j = 0; j < solver_.shapeCount(); ++j) (*endedOn_)(f, j) = state_[j];
}

namespace {

// A marker is a gap in a frame when any of its coordinates is not finite.
bool isGap(const double* d) {
  return !(std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]));
}

}  // namespace

void SetWeightSolver::State::solve(const double* displacementMm, double* weights) {
  const int n = solver_.shapeCount();
  const RowMajorMatrix& basis = solver_.basisRows();
  c_.setZero();
  gaps_.clear();
  for (int m : markers_) {
    const double* d = displacementMm + 3 * m;
    if (isGap(d)) {
      gaps_.push_back(m);
      continue;
    }
    // c += B_r^T d_r, element by element as B^T d over rows in order, from contiguous rows.
    for (int a = 0; a < 3; ++a) detail::addScaledAny(c_.data(), &basis(3 * m + a, 0), d[a], n);
  }
  solveSystem(weights);
}

void SetWeightSolver::State::selectSystem() {
  system_ = &gramOfSet_;
  systemCache_ = cached_ ? &factorCache_ : nullptr;
  systemFactor_ = &unconstrainedFactor_;
  if (gaps_.empty()) return;
  if (!gapGramValid_ || gaps_ != gapMarkers_) {
    // Removing the few gap markers from the precomputed Gram costs 3 rank-one updates each,
    // far less than rebuilding it from the markers present.
    h_ = gramOfSet_;
    for (int m : gaps_) h_ -= solver_.markerGram(m);
    gapMarkers_ = gaps_;
    gapGramValid_ = true;
    gapFactorCache_.clear();
    if (solver_.mode() == SolverMode::Unconstrained)
      gapUnconstrainedFactor_ = unconstrainedFactorOf(h_);
  }
  system_ = &h_;
  systemCache_ = cached_ ? &gapFactorCache_ : nullptr;
  systemFactor_ = &gapUnconstrainedFactor_;
}

void SetWeightSolver::State::solveSystem(double* weights) {
  const int n = solver_.shapeCount();
  selectSystem();
  if (solver_.mode() == SolverMode::Unconstrained) {
    Eigen::Map<Eigen::VectorXd>(weights, n) = c_;
    choleskySolveRows(systemFactor_->data(), n, weights);
    return;
  }
  const int iterations =
      qp_.solve(*system_, systemCache_, c_, solver_.lowerBound(), solver_.upperBound(), w_, state_);
  if (iterations < 0) ++nonConverged_;
  iterations_ += iterations < 0 ? 0 : iterations;
  Eigen::Map<Eigen::VectorXd>(weights, n) = w_;
}

void SetWeightSolver::State::solveFrames(const RowMajorMatrix& displacementsMm,
                                         const std::vector<char>& frameValid,
                                         RowMajorMatrix& weights) {
  const int n = solver_.shapeCount();
  const int frames = static_cast<int>(displacementsMm.rows());
  weights.resize(frames, n);
  if (!solver_.basisFinite()) {
    // The blocks stand a gap's rows in as zeros, which adds nothing only to a finite basis.
    for (int f = 0; f < frames; ++f) {
      if (frameValid[f]) {
        startFrame(f);
        solve(displacementsMm.row(f).data(), weights.row(f).data());
        endFrame(f);
      } else {
        weights.row(f).setConstant(std::numeric_limits<double>::quiet_NaN());
      }
    }
    return;
  }
  blockRows_.clear();
  for (int m : markers_)
    for (int a = 0; a < 3; ++a) blockRows_.push_back(3 * m + a);
  blockFrames_.assign(blockRows_.size() * kFrameBlock, 0.0);
  blockSystems_.resize(static_cast<std::size_t>(n) * kFrameBlock);
  for (int f = 0; f < frames;) {
    const int lanes = gatherBlock(displacementsMm, frameValid, f, weights);
    if (lanes == 0) break;
    detail::blockRightHandSides(solver_.basis().data(), solver_.basis().rows(), n,
                                blockRows_.data(), static_cast<int>(blockRows_.size()),
                                blockFrames_.data(), blockSystems_.data());
    if (solver_.mode() == SolverMode::Unconstrained && lanesShareGaps(lanes))
      solveBlockTogether(lanes, weights);
    else
      solveBlockInOrder(lanes, weights);
  }
}

int SetWeightSolver::State::gatherBlock(const RowMajorMatrix& displacementsMm,
                                        const std::vector<char>& frameValid, int& f,
                                        RowMajorMatrix& weights) {
  const int frames = static_cast<int>(displacementsMm.rows());
  const int setSize = static_cast<int>(markers_.size());
  int lanes = 0;
  laneGaps_.clear();
  laneGapsBegin_[0] = 0;
  for (; f < frames && lanes < kFrameBlock; ++f) {
    if (!frameValid[f]) {
      weights.row(f).setConstant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const double* frame = displacementsMm.row(f).data();
    for (int i = 0; i < setSize; ++i) {
      const int m = markers_[i];
      const double* d = frame + 3 * m;
      const bool gap = isGap(d);
      if (gap) laneGaps_.push_back(m);
      // A gap's rows as +0: B(r, j) * 0 is +-0, and c_j + +-0 is c_j, since c_j starts at +0
      // and a sum that starts at +0 is never -0 in round-to-nearest. The sums of the
      // markers present are then solve()'s.
      for (int a = 0; a < 3; ++a)
        blockFrames_[static_cast<std::size_t>(3 * i + a) * kFrameBlock + lanes] = gap ? 0.0 : d[a];
    }
    frameOfLane_[lanes] = f;
    laneGapsBegin_[++lanes] = static_cast<int>(laneGaps_.size());
  }
  if (lanes > 0)
    for (int l = lanes; l < kFrameBlock; ++l)  // the lanes no frame fills this time
      for (std::size_t r = 0; r < blockRows_.size(); ++r) blockFrames_[r * kFrameBlock + l] = 0.0;
  return lanes;
}

bool SetWeightSolver::State::lanesShareGaps(int lanes) const {
  for (int l = 1; l < lanes; ++l)
    if (laneGapsBegin_[l + 1] - laneGapsBegin_[l] != laneGapsBegin_[1] ||
        !std::equal(laneGaps_.begin() + laneGapsBegin_[l],
                    laneGaps_.begin() + laneGapsBegin_[l + 1], laneGaps_.begin()))
      return false;
  return true;
}

void SetWeightSolver::State::takeLaneGaps(int lane) {
  gaps_.assign(laneGaps_.begin() + laneGapsBegin_[lane],
               laneGaps_.begin() + laneGapsBegin_[lane + 1]);
}

void SetWeightSolver::State::solveBlockTogether(int lanes, RowMajorMatrix& weights) {
  const int n = solver_.shapeCount();
  takeLaneGaps(0);
  selectSystem();
  detail::blockSolveRows(systemFactor_->data(), n, blockSystems_.data());
  for (int l = 0; l < lanes; ++l) {
    double* w = weights.row(frameOfLane_[l]).data();
    for (int j = 0; j < n; ++j) w[j] = blockSystems_[static_cast<std::size_t>(j) * kFrameBlock + l];
  }
}

void SetWeightSolver::State::solveBlockInOrder(int lanes, RowMajorMatrix& weights) {
  const int n = solver_.shapeCount();
  for (int l = 0; l < lanes; ++l) {
    for (int j = 0; j < n; ++j)
      c_[j] = blockSystems_[static_cast<std::size_t>(j) * kFrameBlock + l];
    takeLaneGaps(l);
    startFrame(frameOfLane_[l]);
    solveSystem(weights.row(frameOfLane_[l]).data());
    endFrame(frameOfLane_[l]);
  }
}

Eigen::MatrixXd WeightSolver::solveFrames(
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& displacements,
    const std::vector<char>& frameValid, const std::vector<int>& markers) const {
  SetWeightSolver set(*this, markers);
  RowMajorMatrix out;
  set.solveFrames(displacements, frameValid, out);
  return out;
}

}  // namespace markerlab
