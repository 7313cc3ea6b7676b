// The numerics of layout design on small synthetic problems: nearest points against a scan of
// every point, the mirror plane of a tilted symmetric cloud, the unconstrained solve's
// simulated error against its closed form, and the A-optimal thinning against an exhaustive
// search.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

#include "core/capture/mirror_plane.h"
#include "core/design/candidates.h"
#include "core/design/layout_choice.h"
#include "core/design/simulated_capture.h"
#include "core/design/simulated_judge.h"
#include "core/util/point_grid.h"
#include "core/util/random.h"

using namespace markerlab;

namespace {

Eigen::Matrix3Xd randomPoints(int n, std::uint64_t seed, double scale) {
  Random r(seed);
  Eigen::Matrix3Xd p(3, n);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) p(a, i) = scale * (r.uniform() - 0.5);
  return p;
}

Eigen::MatrixXd randomBasis(int sites, int shapes, std::uint64_t seed) {
  Random r(seed);
  Eigen::MatrixXd b(3 * sites, shapes);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = 5.0 * r.normal();
  return b;
}

}  // namespace

TEST(PointGrid, NearestAndNextAgreeWithAScanOfEveryPoint) {
  Eigen::Matrix3Xd p = randomPoints(2000, 3, 200.0);
  p.col(1500) = p.col(17);  // a tie: the lower index wins, as in the scan
  const PointGrid grid(p);
  const Eigen::Matrix3Xd queries = randomPoints(300, 4, 260.0);  // some outside the cloud
  for (Eigen::Index q = 0; q <= queries.cols(); ++q) {
    const Eigen::Vector3d x = q < queries.cols() ? Eigen::Vector3d(queries.col(q))
                                                 : Eigen::Vector3d(p.col(17));
    int best = -1;
    double d1 = INFINITY, d2 = INFINITY;
    for (Eigen::Index i = 0; i < p.cols(); ++i) {
      const double d = (p.col(i) - x).norm();
      if (d < d1) d2 = d1, d1 = d, best = static_cast<int>(i);
      else if (d < d2) d2 = d;
    }
    const NearestPoint n = grid.nearest(x);
    ASSERT_EQ(n.index, best) << "query " << q;
    EXPECT_DOUBLE_EQ(n.distance, d1);
    EXPECT_DOUBLE_EQ(n.next, d2);
  }
  const std::vector<int> near = grid.within(p.col(5), 20.0);
  int count = 0;
  for (Eigen::Index i = 0; i < p.cols(); ++i) count += (p.col(i) - p.col(5)).norm() <= 20.0;
  EXPECT_EQ(static_cast<int>(near.size()), count);
}

TEST(MirrorPlane, FoundOnATiltedShiftedSymmetricCloud) {
  // Half a cloud and its mirror image through x = 0, then turned and moved: the fit must find
  // the turned plane, not x = 0.
  const Eigen::Matrix3Xd half = randomPoints(400, 9, 100.0).cwiseAbs();
  Eigen::Matrix3Xd p(3, 2 * half.cols());
  p << half, half;
  p.row(0).tail(half.cols()) *= -1.0;
  p(1, 0) += 50.0;  // break the cloud's other symmetries a little
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.3).normalized())).toRotationMatrix();
  const Eigen::Vector3d shift(12, -30, 7);
  const Eigen::Matrix3Xd q = (turn * p).colwise() + shift;
  const MirrorPlane plane = fitMirrorPlane(q, PointGrid(q));
  const Eigen::Vector3d expectedNormal = turn.col(0);
  EXPECT_NEAR(std::abs(plane.n.dot(expectedNormal)), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(plane.signedDistance(shift)), 0.0, 1e-6);
  for (Eigen::Index i = 1; i < half.cols(); ++i)
    EXPECT_LT((plane.reflect(q.col(i)) - q.col(i + half.cols())).norm(), 1e-6);
}

TEST(SimulatedJudge, UnconstrainedErrorAgreesWithItsClosedForm) {
  // sigma^2 trace((B_S^T B_S)^-1) per weight, computed here from the basis alone.
  const int sites = 12, shapes = 6;
  const Eigen::MatrixXd basis = randomBasis(sites, shapes, 21);
  Random r(5);
  Eigen::MatrixXd weights(3000, shapes);
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights.data()[i] = r.uniform();
  const double noise = 0.2;
  const SimulatedJudge judge(basis, weights, noise, 77, SolverMode::Unconstrained);
  for (const std::vector<int>& set : {std::vector<int>{0, 1, 2}, std::vector<int>{1, 4, 5, 7, 9},
                                      std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}}) {
    Eigen::MatrixXd b(3 * set.size(), shapes);
    for (std::size_t k = 0; k < set.size(); ++k) b.middleRows(3 * k, 3) = basis.middleRows(3 * set[k], 3);
    const double expected = noise * noise * (b.transpose() * b).inverse().trace() / shapes;
    EXPECT_NEAR(judge.closedFormMse(set) / expected, 1.0, 1e-6);
    // 3000 frames x 6 weights: the simulated MSE's relative spread is about 2 %.
    EXPECT_NEAR(judge.judge(set).mse() / expected, 1.0, 0.05) << set.size() << " sites";
  }
}

TEST(SimulatedCapture, NoiseHasTheAskedSpreadAndDependsOnlyOnSeedAndFrame) {
  const Eigen::MatrixXd basis = randomBasis(40, 3, 2);
  const Eigen::MatrixXd weights = builtinWeightMix(3, 2000, 8);
  const FrameMatrix a = simulateDisplacements(basis, weights, 0.2, 11);
  const FrameMatrix clean = weights * basis.transpose();
  const double rms = std::sqrt((a - clean).squaredNorm() / static_cast<double>(a.size()));
  EXPECT_NEAR(rms, 0.2, 0.002);
  // Frame 10 of a shorter capture is frame 10 of the longer one.
  const FrameMatrix b = simulateDisplacements(basis, weights.topRows(20), 0.2, 11);
  EXPECT_EQ(a.row(10), b.row(10));
  // The built-in mix: each shape alone at 1, then 2..6 shapes (here all 3) in (0, 1].
  EXPECT_EQ(weights.topRows(3), Eigen::MatrixXd::Identity(3, 3));
  for (Eigen::Index f = 3; f < weights.rows(); ++f) {
    EXPECT_GE((weights.row(f).array() > 0).count(), 2);
    EXPECT_LE(weights.row(f).maxCoeff(), 1.0);
  }
}

TEST(LayoutChoice, ThinningAgreesWithExhaustiveSearchOfTheClosedForm) {
  // One step of backward elimination tries every removal: at 9 of 10 units its Woodbury
  // downdate must find exactly the exhaustive optimum. Further down it is greedy; the design
  // only thins to three times its budget, and at half the units or more it stays within 5 %
  // of the optimum here (at 2 sites of 10 it is a third worse: why the thinning stops early).
  const int sites = 10, shapes = 4;
  const Eigen::MatrixXd basis = randomBasis(sites, shapes, 31);
  const SimulatedJudge judge(basis, builtinWeightMix(shapes, 300, 3), 0.2, 5, SolverMode::Bounded);
  std::vector<std::vector<int>> units;
  for (int s = 0; s < sites; ++s) units.push_back({s});
  for (int keep : {9, 8, 6, 5}) {
    const std::vector<int> thinned = thinUnitsByClosedForm(judge.solver(), units, {}, keep, 1);
    ASSERT_EQ(static_cast<int>(thinned.size()), keep);
    double best = INFINITY;
    for (int mask = 0; mask < (1 << sites); ++mask) {
      if (__builtin_popcount(static_cast<unsigned>(mask)) != keep) continue;
      std::vector<int> set;
      for (int s = 0; s < sites; ++s)
        if (mask >> s & 1) set.push_back(s);
      best = std::min(best, judge.closedFormMse(set));
    }
    if (keep == 9)
      EXPECT_NEAR(judge.closedFormMse(thinned) / best, 1.0, 1e-9);
    else
      EXPECT_LE(judge.closedFormMse(thinned), 1.05 * best) << keep << " sites";
  }
}

TEST(SiteUnits, PairsListedAtTheirFirstSiteMidlineAlone) {
  const std::vector<int> partner{3, 1, 4, 0, 2};
  const auto units = siteUnits(partner);
  ASSERT_EQ(units.size(), 3u);
  EXPECT_EQ(units[0], (std::vector<int>{0, 3}));
  EXPECT_EQ(units[1], (std::vector<int>{1}));
  EXPECT_EQ(units[2], (std::vector<int>{2, 4}));
}
