#pragma once
// Blendshape weights of a frame: w = argmin |B_S w - d_S|^2 (+ a tiny ridge) over the
// coordinates of the face markers S used and valid in that frame, with bounds on w.
#include <Eigen/Core>
#include <cstdint>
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

// Box-constrained strictly convex QP: minimise 0.5 w^T H w - c^T w, lower <= w <= upper,
// by block principal pivoting with a primal active-set method (Lawson & Hanson 1974,
// generalised to two bounds as in Stark & Parker's BVLS) as the fallback. Exact: it ends on
// the active set whose equality-constrained minimiser satisfies the KKT conditions, solved by
// Cholesky. `w` and `state` carry a warm start from one
// call to the next (w must be feasible; state -1 at lower, +1 at upper, 0 free).
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Cholesky factors of the free-set blocks of one matrix H, keyed by the free set (a bit per
// variable, so at most 64 variables). The factor of a free set is a pure function of H and
// the set, so a factor taken from here is the very one a fresh factorisation would give.
// Each entry is the factor as choleskyRowsOf leaves it.
class FreeSetFactorCache {
 public:
  static constexpr int kMaxVariables = 64;
  explicit FreeSetFactorCache(std::size_t maxEntries = 512);
  const double* find(std::uint64_t freeSet) const;
  // Storage for the factor of a free set not yet cached (nf * nf doubles), valid until the
  // next insert or clear. When full, the cache starts over: entries are only ever a speed-up,
  // never part of the answer.
  double* insert(std::uint64_t freeSet, int nf);
  void clear();
  std::size_t size() const { return filled_.size(); }
  long long hits() const { return hits_; }
  long long misses() const { return misses_; }

 private:
  std::size_t slotOf(std::uint64_t freeSet) const;
  // An open-addressing table (linear probing, at most half full) from free set to its factor,
  // in chunks of kChunk doubles that are kept when the cache starts over: once the cache has
  // filled the first time, a new factor costs no allocation. It starts over at maxEntries
  // factors or kMaxChunks chunks: each solver keeps two caches, and memory that is touched
  // for the first time costs a page fault (at 8 MB each, 4 600 more on the virtual study).
  static constexpr std::size_t kChunk = 8192;  // a factor of 64 variables fits
  // 2 MB: more buys no hits on the virtual study's takes (only the bench's replayed frames).
  static constexpr std::size_t kMaxChunks = 32;
  std::vector<std::uint64_t> keys_;
  std::vector<double*> factors_;     // null: a free slot
  std::vector<std::size_t> filled_;  // the slots in use
  std::vector<std::unique_ptr<double[]>> chunks_;
  std::size_t chunk_ = 0, used_ = 0;  // where the next factor goes: chunks_[chunk_] + used_
  std::size_t maxEntries_;
  int shift_ = 63;
  mutable long long hits_ = 0;
  long long misses_ = 0;
};

class BoxQpSolver {
 public:
  explicit BoxQpSolver(int n = 0);
  void resize(int n);
  // Returns the number of active-set iterations, or -1 when the iteration cap was reached (w is
  // then feasible but not optimal). The straightforward path: a fresh factorisation of the
  // free set at every step, the gradient as a product with the whole of H.
  int solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, double lower, double upper,
            Eigen::VectorXd& w, std::vector<signed char>& state);
  // The same steps and the same numbers, bit for bit, with the factors of free sets seen
  // before taken from `cache` (when given: it must hold factors of this H only, and H have
  // at most 64 variables), new factors and the forward solve vectorised across rows, and the
  // products with H skipping the exact zeros of w. c must have no -0 entry.
  int solve(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
            double lower, double upper, Eigen::VectorXd& w, std::vector<signed char>& state);

 private:
  template <bool Fast>
  int solveImpl(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
                double lower, double upper, Eigen::VectorXd& w, std::vector<signed char>& state);
  template <bool Fast>
  int solveActiveSet(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
                     double lower, double upper, Eigen::VectorXd& w,
                     std::vector<signed char>& state);
  // The free minimiser z_ (solveFree or solveFreeCached), and the gradient with its rounding
  // bound (the whole of it, or boundGradients).
  template <bool Fast>
  bool freeMinimiser(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
                     const Eigen::VectorXd& w, const std::vector<signed char>& state);
  template <bool Fast>
  void gradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c);
  bool solveFree(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                 const std::vector<signed char>& state);
  bool solveFreeCached(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                       const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                       const std::vector<signed char>& state);
  Eigen::MatrixXd factor_;
  std::vector<double> factorRows_;  // a fresh factor of the fast path without a cache
  void gradientError(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::VectorXd& w);
  // gradient_ and gradientError_ by columns, skipping the exact zeros of z_.
  void boundGradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c);
  Eigen::VectorXd rhs_, z_, gradient_, gradientError_;
  std::vector<int> free_;
  std::vector<char> infeasible_;  // of the current pivot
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
  // Every frame of a take in order, as solve() frame by frame gives them, bit for bit
  // (displacements: frames x 3 per face marker of the basis). Rows of frames that are not
  // valid (frameValid[f] == 0) come out NaN and are skipped, warm start and all. Faster: the
  // right-hand sides B_S^T d of 16 frames at a time with the frames as vector lanes, and in
  // mode none, whose frames do not depend on each other, the triangular solves as well.
  void solveFrames(const RowMajorMatrix& displacementsMm, const std::vector<char>& frameValid,
                   RowMajorMatrix& weights);
  void resetWarmStart();
  int nonConverged() const { return nonConverged_; }
  long long iterations() const { return iterations_; }  // active-set iterations so far
  const std::vector<int>& markers() const { return markers_; }
  const FreeSetFactorCache& factorCache() const { return factorCache_; }

 private:
  // The system of c_ and gaps_: the Gram, its factor cache and, for mode none, its factor.
  void selectSystem();
  // Weights from c_ and gaps_ (the warm start carried).
  void solveSystem(double* weights);

  const WeightSolver& solver_;
  std::vector<int> markers_;
  const Eigen::MatrixXd* system_ = nullptr;
  FreeSetFactorCache* systemCache_ = nullptr;
  const std::vector<double>* systemFactor_ = nullptr;
  // solveFrames' blocks: the frames' rows of the set, their right-hand sides, their gaps.
  std::vector<double> blockFrames_, blockSystems_;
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

// In-place Cholesky of the leading n x n block: reads the upper triangle, leaves U (A = U^T U)
// there. False if not positive definite.
bool choleskyInPlace(Eigen::MatrixXd& a, int n);
// Solves L L^T x = b in place with the factor from choleskyInPlace.
void choleskySolveInPlace(const Eigen::MatrixXd& factor, int n, double* b);
// choleskyInPlace of the submatrix a(indices, indices) (n of them, ascending), the same
// numbers bit for bit, into u as rows of U: u[k * n + i] = U(k, i) for i >= k (below the
// diagonal: unspecified). Each entry gets its terms in choleskyInPlace's order, but the
// entries of a row are computed together (vectorised). False if not positive definite.
bool choleskyRowsOf(const Eigen::MatrixXd& a, const int* indices, int n, double* u);
// choleskySolveInPlace's numbers, bit for bit, from the factor of choleskyRowsOf.
void choleskySolveRows(const double* u, int n, double* b);

}  // namespace markerlab
