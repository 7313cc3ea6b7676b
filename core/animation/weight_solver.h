#pragma once
// Blendshape weights of a frame: w = argmin |B_S w - d_S|^2 (+ a tiny ridge) over the
// coordinates of the face markers S used and valid in that frame, with bounds on w.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace markerlab {

enum class SolverMode {
  Unconstrained,  // "none": plain least squares
  NonNegative,    // "nonneg": w >= 0
  Bounded,        // "bounded": 0 <= w <= 1, the default (blendshape weights are fractions)
};
std::string toString(SolverMode mode);
SolverMode parseSolverMode(const std::string& text);  // throws InputError

// The ridge is relativeRidge * trace(B^T B) / shapes of the whole basis (all face markers), the
// same for every marker set. It makes the answer unique when a small set gives fewer equations
// than shapes (4 markers = 12 coordinates against 47 shapes), and is far too small to move a
// well-posed answer measurably (see docs/algorithm.md for the figures).
inline constexpr double kDefaultRelativeRidge = 1e-10;

// Frames as rows: a frame's displacements or weights are contiguous.
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Per frame of a take, the active set a bounded solve ended on (frames x shapes: -1 at the
// lower bound, +1 at the upper, 0 free). Another marker set's solve of the same frames can
// start from it: sets one unit apart mostly share their active sets, where the previous
// frame's (the default warm start) is far off when the frames solved are far apart. The
// answer is the same minimiser either way (the problem is strictly convex); only the path to
// it, and so the last bits, differ.
using FrameActiveSets = Eigen::Matrix<signed char, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class FreeSetFactorCache;  // core/animation/detail/factor_cache.h
class WeightSolver;

// Solves the frames of a take with one marker set. Keeps the warm start from the previous frame
// (frames of a take are solved in order, so consecutive solves are usually one iteration).
class SetWeightSolver {
 public:
  SetWeightSolver(const WeightSolver& solver, std::vector<int> markers);
  ~SetWeightSolver();
  // displacementMm: 3 per face marker of the basis (NaN for gaps). Writes weights (shapes).
  // A marker of the set that is invalid in this frame is left out of the equations.
  void solve(const double* displacementMm, double* weights);
  // Every frame of a take in order, as solve() frame by frame gives them, bit for bit
  // (displacements: frames x 3 per face marker of the basis). Rows of frames that are not
  // valid (frameValid[f] == 0) come out NaN and are skipped, warm start and all. Faster: the
  // right-hand sides B_S^T d of 16 frames at a time with the frames as vector lanes, and in
  // mode none, whose frames do not depend on each other, the triangular solves as well.
  void solveFrames(const RowMajorMatrix& displacementsMm, const std::vector<char>& frameValid,
                   RowMajorMatrix& weights);
  // The same frames, each bounded frame started from its row of `startFrom` instead of the
  // previous frame's active set (when given: frames x shapes), and each frame's final active
  // set written to `endedOn` (when given; the rows of frames not solved are left 0). Mode none
  // has no active sets: it ignores `startFrom` and leaves `endedOn` 0.
  void solveFrames(const RowMajorMatrix& displacementsMm, const std::vector<char>& frameValid,
                   RowMajorMatrix& weights, const FrameActiveSets* startFrom,
                   FrameActiveSets* endedOn);
  void resetWarmStart();
  int nonConverged() const;
  long long iterations() const;  // active-set iterations so far
  const std::vector<int>& markers() const;
  // The factors of the free sets of frames without gaps (core/animation/detail/factor_cache.h).
  const FreeSetFactorCache& factorCache() const;

 private:
  struct State;  // weight_solver.cpp: the systems, their factors and caches, the warm start
  std::unique_ptr<State> s_;
};

class WeightSolver {
 public:
  // basisMm: 3 rows per face marker x shapes (displacements from the neutral).
  WeightSolver(Eigen::MatrixXd basisMm, SolverMode mode,
               double relativeRidge = kDefaultRelativeRidge);
  int shapeCount() const { return static_cast<int>(basis_.cols()); }
  int markerCount() const { return static_cast<int>(basis_.rows() / 3); }
  SolverMode mode() const { return mode_; }
  double ridge() const { return ridge_; }
  const Eigen::MatrixXd& basis() const { return basis_; }
  // The basis with rows contiguous: row 3 m + a is B's row of axis a of marker m.
  const RowMajorMatrix& basisRows() const { return basisRows_; }
  const Eigen::MatrixXd& markerGram(int marker) const { return markerGram_[marker]; }
  bool basisFinite() const { return basisFinite_; }
  double lowerBound() const;
  double upperBound() const;

  // Convenience: all frames of `displacements` (frames x 3 * markers) with the given markers;
  // rows of frames that are not valid (frameValid[f] == 0) are left NaN.
  Eigen::MatrixXd solveFrames(
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& displacements,
      const std::vector<char>& frameValid, const std::vector<int>& markers) const;

 private:
  Eigen::MatrixXd basis_;
  RowMajorMatrix basisRows_;
  SolverMode mode_;
  double ridge_;
  bool basisFinite_ = true;
  std::vector<Eigen::MatrixXd> markerGram_;  // B_m^T B_m per marker
};

}  // namespace markerlab
