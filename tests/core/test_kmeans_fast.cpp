// The fast paths against the reference Lloyd written from docs/algorithm.md
// (tests/reference, no code shared): the same results, bit for bit, for many seeds, sizes and
// k, including data made of exact ties and runs that re-seed empty clusters. And the SSE2,
// AVX2 and AVX-512 kernels against each other on the same inputs, so that the output never
// depends on the CPU it was computed on (a path the CPU lacks is left out: with no AVX2 the
// comparisons of paths are skipped, only SSE2 runs there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "core/selection/detail/kmeans_workspace.h"
#include "core/selection/kmeans.h"
#include "core/util/random.h"
#include "core/util/simd.h"
#include "tests/reference/kmeans_reference.h"

using namespace markerlab;

namespace {

PointMatrix gaussianRows(int n, int q, std::uint64_t seed) {
  Random random(seed);
  PointMatrix rows(n, q);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < q; ++j) rows(i, j) = random.normal() / std::sqrt(n);
  return rows;
}

// Orthonormal columns, as PFA sees them: the rows of a PCA eigenvector matrix.
PointMatrix eigenvectorRows(int n, int q, std::uint64_t seed) {
  Eigen::MatrixXd g = gaussianRows(n, q, seed);
  Eigen::MatrixXd u = Eigen::MatrixXd::Identity(n, q);
  for (int j = 0; j < q; ++j) {  // Gram-Schmidt
    Eigen::VectorXd v = g.col(j);
    for (int i = 0; i < j; ++i) v -= u.col(i).dot(v) * u.col(i);
    u.col(j) = v.normalized();
  }
  return u;
}

// Small integers: distances are exact, so ties are real and every tie rule is exercised.
PointMatrix latticeRows(int n, int q, int values, std::uint64_t seed) {
  Random random(seed);
  PointMatrix rows(n, q);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < q; ++j) rows(i, j) = static_cast<double>(random.below(values));
  return rows;
}

void expectSame(const KMeansResult& a, const KMeansResult& b, const std::string& what) {
  ASSERT_EQ(a.assignment, b.assignment) << what;
  ASSERT_EQ(a.representatives, b.representatives) << what;
  ASSERT_EQ(a.iterations, b.iterations) << what;
  ASSERT_EQ(a.converged, b.converged) << what;
  ASSERT_EQ(a.centroids.rows(), b.centroids.rows()) << what;
  ASSERT_EQ(a.centroids.cols(), b.centroids.cols()) << what;
  for (Eigen::Index i = 0; i < a.centroids.size(); ++i)  // bit for bit
    ASSERT_EQ(std::memcmp(&a.centroids.data()[i], &b.centroids.data()[i], sizeof(double)), 0)
        << what << " centroid entry " << i;
}

// Returns how many of the runs re-seeded a cluster.
int compareMany(const PointMatrix& points, const std::vector<int>& ks, int seeds,
                const std::string& what, KMeansOptions options = {}) {
  int reseededRuns = 0;
  KMeansWorkspace workspace;  // reused across runs, as in PFA
  KMeansResult fast;
  for (int k : ks) {
    if (k > points.rows()) continue;
    for (int s = 0; s < seeds; ++s) {
      Random random(99, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(s));
      const std::vector<int> start = drawDistinct(static_cast<int>(points.rows()), k, random);
      bool reseeded = false;
      const KMeansResult slow = reference::lloyd(points, start, options.maxIterations, &reseeded);
      reseededRuns += reseeded;
      kMeansFastFrom(points, start.data(), k, options, workspace, fast);
      expectSame(fast, slow, what + " k=" + std::to_string(k) + " seed=" + std::to_string(s));
    }
  }
  return reseededRuns;
}

// Every SIMD path this CPU has (SSE2, AVX2, AVX-512) against SSE2 and SSE2 against Lloyd.
void compareOnBothPaths(const PointMatrix& points, const std::vector<int>& ks, int seeds,
                        const std::string& what) {
  const std::vector<SimdPath> paths = supportedSimdPaths();
  KMeansWorkspace workspaces[3];  // one per path, reused across runs as in PFA
  KMeansResult results[3];
  for (int k : ks) {
    if (k > points.rows()) continue;
    for (int s = 0; s < seeds; ++s) {
      Random random(7, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(s));
      const std::vector<int> start = drawDistinct(static_cast<int>(points.rows()), k, random);
      for (std::size_t p = 0; p < paths.size(); ++p) {
        ScopedSimdPath path(paths[p]);
        kMeansFastFrom(points, start.data(), k, {}, workspaces[p], results[p]);
      }
      const std::string where = what + " k=" + std::to_string(k) + " seed=" + std::to_string(s);
      for (std::size_t p = 1; p < paths.size(); ++p)
        expectSame(results[p], results[0], where + " (" + toString(paths[p]) + ")");
      expectSame(results[0], reference::lloyd(points, start), where + " (Lloyd)");
    }
  }
}

#define MARKERLAB_REQUIRE_AVX2() \
  if (!avx2Supported()) GTEST_SKIP() << "this CPU has no AVX2: only the SSE2 path runs"

}  // namespace

TEST(KMeansFast, SameAsLloydOnEigenvectorRows) {
  for (int n : {30, 120, 210})
    for (int q : {3, 10, 30})
      if (q < n)
        compareMany(eigenvectorRows(n, q, n * 100 + q), {1, 2, 5, 10, 40, 100}, 12,
                    "eigenvectors n=" + std::to_string(n) + " q=" + std::to_string(q));
}

TEST(KMeansFast, SameAsLloydOnGaussianRows) {
  for (int n : {7, 19, 64})
    for (int q : {1, 2, 9})
      compareMany(gaussianRows(n, q, n + 7 * q), {1, 2, 3, 6, 18, 60}, 25,
                  "gaussian n=" + std::to_string(n) + " q=" + std::to_string(q));
}

TEST(KMeansFast, SameAsLloydOnExactTiesAndDuplicates) {
  // Few distinct values: many duplicate rows, equidistant centroids and empty clusters.
  int reseededRuns = 0;
  for (int values : {2, 3, 5})
    for (int q : {1, 2, 4})
      reseededRuns +=
          compareMany(latticeRows(40, q, values, 10 * values + q), {2, 3, 4, 8, 16, 40}, 25,
                      "lattice values=" + std::to_string(values) + " q=" + std::to_string(q));
  RecordProperty("reseeded_runs", reseededRuns);
  EXPECT_GT(reseededRuns, 0) << "no run re-seeded a cluster: the rule went untested";
}

TEST(KMeansFast, SameAsLloydAtTheIterationCap) {
  for (int cap : {1, 2, 3})
    compareMany(eigenvectorRows(120, 10, 5), {10, 40}, 10, "cap=" + std::to_string(cap),
                KMeansOptions{cap});
}

TEST(KMeansFast, ReseedsAnEmptyClusterLikeLloyd) {
  // Worked by hand (exact fractions): from the centroids at points 0, 1, 2, iteration 3 leaves
  // cluster 1 without points; the point farthest from its centroid in a cluster that keeps
  // another is point 5 (distance 5 to (0, 5)), which re-seeds it. Iteration 4 changes nothing:
  // cluster 2's mean is (5.25, 2.5), and points 1 and 2 tie at 0.8125 from it (the lower
  // index represents it).
  PointMatrix rows(6, 2);
  rows << 4, 1, 6, 3, 6, 2, 0, 5, 5, 4, 1, 7;
  bool reseeded = false;
  const KMeansResult slow = reference::lloyd(rows, {0, 1, 2}, 300, &reseeded);
  EXPECT_TRUE(reseeded);
  EXPECT_EQ(slow.assignment, (std::vector<int>{2, 2, 2, 0, 2, 1}));
  EXPECT_EQ(slow.representatives, (std::vector<int>{3, 5, 1}));
  EXPECT_EQ(slow.iterations, 4);
  EXPECT_TRUE(slow.converged);
  EXPECT_EQ(slow.centroids(2, 0), 5.25);
  EXPECT_EQ(slow.centroids(2, 1), 2.5);
  expectSame(kMeansFastFrom(rows, {0, 1, 2}), slow, "reseed");
  // Two far groups of three in one dimension, from starts inside one group or across both:
  // no cluster empties there, and both agree.
  PointMatrix line(6, 1);
  line << 0.0, 0.1, 0.2, 10.0, 10.1, 10.2;
  for (const std::vector<int>& start :
       std::vector<std::vector<int>>{{0, 1, 2}, {3, 4, 5}, {2, 1, 0}, {0, 3, 4}})
    expectSame(kMeansFastFrom(line, start), reference::lloyd(line, start), "two groups");
}

TEST(KMeansFast, SameAsLloydForEveryUnrolledDimension) {
  // The distance kernel is unrolled per dimension count up to 12; 13 takes the general loop.
  for (int q = 1; q <= 13; ++q)
    compareMany(eigenvectorRows(45, q, 300 + q), {2, 5, 13, 45}, 6,
                "unrolled q=" + std::to_string(q));
}

// One workspace keeps the points it prepared (transposed, with their norms) from run to run;
// runs that alternate between points of the same shape, points that differ in one entry only,
// and paths of different block sizes each get their own points' answer.
TEST(KMeansFast, OneWorkspaceAcrossDifferentPointsAndPaths) {
  const PointMatrix a = eigenvectorRows(90, 4, 3), b = eigenvectorRows(90, 4, 4);
  PointMatrix nearlyA = a;
  nearlyA(57, 2) = std::nextafter(nearlyA(57, 2), 1.0);
  const PointMatrix* sequence[] = {&a, &b, &a, &nearlyA, &a, &a, &b};
  KMeansWorkspace workspace;
  KMeansResult fast;
  const std::vector<SimdPath> paths = supportedSimdPaths();
  for (int run = 0; run < 3 * 7; ++run) {
    const PointMatrix& points = *sequence[run % 7];
    const ScopedSimdPath path(paths[static_cast<std::size_t>(run / 7) % paths.size()]);
    Random random(5, static_cast<std::uint64_t>(run));
    const std::vector<int> start = drawDistinct(90, 12, random);
    kMeansFastFrom(points, start.data(), 12, {}, workspace, fast);
    expectSame(fast, reference::lloyd(points, start), "run " + std::to_string(run));
  }
}

TEST(SimdPaths, NamesAndForcing) {
  EXPECT_EQ(toString(SimdPath::Sse2), "sse2");
  EXPECT_EQ(toString(SimdPath::Avx2), "avx2");
  EXPECT_EQ(toString(SimdPath::Avx512), "avx512");
  {
    ScopedSimdPath path(SimdPath::Sse2);
    EXPECT_EQ(simdPath(), SimdPath::Sse2);
  }
  // A wider path implies the narrower ones, and the default is the widest there is.
  const std::vector<SimdPath> paths = supportedSimdPaths();
  ASSERT_FALSE(paths.empty());
  EXPECT_EQ(paths.front(), SimdPath::Sse2);
  EXPECT_EQ(avx2Supported(), paths.size() >= 2);
  EXPECT_EQ(avx512Supported(), paths.size() == 3);
  if (!std::getenv("MARKERLAB_SIMD")) {
    EXPECT_EQ(simdPath(), paths.back());
  }
  for (SimdPath path : {SimdPath::Avx2, SimdPath::Avx512}) {
    if (!simdSupported(path)) {
      EXPECT_THROW(setSimdPath(path), std::exception);
    }
  }
}

TEST(SimdPaths, KMeansSameOnEigenvectorRows) {
  MARKERLAB_REQUIRE_AVX2();
  // n around and off the blocks of 4, 8 and 16 points; q of the unrolled kernels and beyond.
  for (int n : {17, 45, 120, 198, 210})
    for (int q : {1, 3, 4, 9, 10, 11, 13, 30})
      if (q < n)
        compareOnBothPaths(eigenvectorRows(n, q, 1000 + 31 * n + q), {1, 2, 5, 10, 20, 40, 100}, 6,
                           "eigenvectors n=" + std::to_string(n) + " q=" + std::to_string(q));
}

TEST(SimdPaths, KMeansSameOnExactTies) {
  MARKERLAB_REQUIRE_AVX2();
  for (int values : {2, 3, 5})
    for (int q : {1, 2, 4})
      compareOnBothPaths(latticeRows(40, q, values, 10 * values + q), {2, 3, 4, 8, 16, 40}, 12,
                         "lattice values=" + std::to_string(values) + " q=" + std::to_string(q));
}
