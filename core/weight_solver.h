#pragma once
// Blendshape weights of a frame: w = argmin |B_S w - d_S|^2 (+ a tiny ridge) over the
// coordinates of the face markers S used and valid in that frame, with bounds on w.
#include <Eigen/Core>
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

// Box-constrained strictly convex QP: minimise 0.5 w^T H w - c^T w, lower <= w <= upper,
// by block principal pivoting with a primal active-set method (Lawson & Hanson 1974,
// generalised to two bounds as in Stark & Parker's BVLS) as the fallback. Exact: it ends on
// the active set whose equality-constrained minimiser satisfies the KKT conditions, solved by
// Cholesky. `w` and `state` carry a warm start from one
// call to the next (w must be feasible; state -1 at lower, +1 at upper, 0 free).
class BoxQpSolver {
 public:
  explicit BoxQpSolver(int n = 0);
  void resize(int n);
  // Returns the number of active-set iterations, or -1 when the iteration cap was reached (w is
  // then feasible but not optimal).
  int solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, double lower, double upper,
            Eigen::VectorXd& w, std::vector<signed char>& state);

 private:
  int solveActiveSet(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, double lower, double upper,
                     Eigen::VectorXd& w, std::vector<signed char>& state);
  bool solveFree(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                 const std::vector<signed char>& state);
  Eigen::MatrixXd factor_;
  void gradientError(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::VectorXd& w);
  Eigen::VectorXd rhs_, z_, gradient_, gradientError_;
  std::vector<int> free_;
};

class WeightSolver;

// Solves the frames of a take with one marker set. Keeps the warm start from the previous frame
// (frames of a take are solved in order, so consecutive solves are usually one iteration).
class SetWeightSolver {
 public:
  SetWeightSolver(const WeightSolver& solver, std::vector<int> markers);
  // displacementMm: 3 per face marker of the basis (NaN for gaps). Writes weights (shapes).
  // A marker of the set that is invalid in this frame is left out of the equations.
  void solve(const double* displacementMm, double* weights);
  void resetWarmStart();
  int nonConverged() const { return nonConverged_; }
  long long iterations() const { return iterations_; }  // active-set iterations so far
  const std::vector<int>& markers() const { return markers_; }

 private:
  const WeightSolver& solver_;
  std::vector<int> markers_;
  Eigen::MatrixXd gramOfSet_;            // B_S^T B_S + ridge
  Eigen::MatrixXd unconstrainedFactor_;  // Cholesky of gramOfSet_ (upper), for mode none
  Eigen::MatrixXd h_;
  Eigen::VectorXd c_, w_;
  std::vector<signed char> state_;
  BoxQpSolver qp_;
  int nonConverged_ = 0;
  long long iterations_ = 0;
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
  const Eigen::MatrixXd& markerGram(int marker) const { return markerGram_[marker]; }
  double lowerBound() const;
  double upperBound() const;

  // Convenience: all frames of `displacements` (frames x 3 * markers) with the given markers;
  // rows of frames that are not valid (frameValid[f] == 0) are left NaN.
  Eigen::MatrixXd solveFrames(
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& displacements,
      const std::vector<char>& frameValid, const std::vector<int>& markers) const;

 private:
  Eigen::MatrixXd basis_;
  SolverMode mode_;
  double ridge_;
  std::vector<Eigen::MatrixXd> markerGram_;  // B_m^T B_m per marker
};

// In-place Cholesky of the leading n x n block: reads the upper triangle, leaves U (A = U^T U)
// there. False if not positive definite.
bool choleskyInPlace(Eigen::MatrixXd& a, int n);
// Solves L L^T x = b in place with the factor from choleskyInPlace.
void choleskySolveInPlace(const Eigen::MatrixXd& factor, int n, double* b);

}  // namespace markerlab
