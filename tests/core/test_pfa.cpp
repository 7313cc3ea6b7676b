#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <set>

#include "core/selection/kmeans.h"
#include "core/selection/pca.h"
#include "core/selection/pfa.h"
#include "core/util/random.h"

using namespace markerlab;

TEST(Pca, ComponentsForAKnownSpectrum) {
  Eigen::VectorXd spectrum(5);
  spectrum << 50, 30, 15, 4, 1;  // cumulative 0.50 0.80 0.95 0.99 1.00
  EXPECT_EQ(componentsForVariance(spectrum, 0.98), 4);
  EXPECT_EQ(componentsForVariance(spectrum, 0.95), 3);  // exactly met: no extra component
  EXPECT_EQ(componentsForVariance(spectrum, 0.50), 1);
  EXPECT_EQ(componentsForVariance(spectrum, 1.0), 5);
}

TEST(Pca, FindsTheVarianceOfIndependentFeatures) {
  // Three features with standard deviations 10, 3 and 1 along the axes: the eigenvalues are
  // their variances, the eigenvectors the axes.
  Random random(1);
  const int frames = 20000;
  Eigen::MatrixXd samples(frames, 3);
  for (int f = 0; f < frames; ++f)
    samples.row(f) << 10 * random.normal() + 5, 3 * random.normal(), random.normal() - 2;
  const PcaResult pca = principalComponents(samples, 0.98);
  EXPECT_NEAR(pca.eigenvalues[0], 100.0, 3.0);
  EXPECT_NEAR(pca.eigenvalues[1], 9.0, 0.3);
  EXPECT_NEAR(pca.eigenvalues[2], 1.0, 0.05);
  EXPECT_EQ(pca.q, 2);  // (100 + 9) / 110 = 0.991
  EXPECT_NEAR(std::abs(pca.components(0, 0)), 1.0, 1e-3);
  EXPECT_NEAR(std::abs(pca.components(1, 1)), 1.0, 1e-3);
  EXPECT_GT(pca.components(0, 0), 0.0);  // sign-normalised
}

TEST(Pca, FewFramesAgreeWithTheCovarianceEigenvectors) {
  // 12 frames of 30 features (rank 11 after centring) with a spectrum that falls off: the
  // SVD path must give the covariance's eigenvalues and sign-normalised eigenvectors.
  Random random(7);
  Eigen::MatrixXd samples(12, 30);
  for (int f = 0; f < samples.rows(); ++f)
    for (int c = 0; c < samples.cols(); ++c) samples(f, c) = random.normal() * 10.0 / (1 + c);
  const PcaResult full = principalComponents(samples, 0.98);
  const PcaResult few = principalComponentsOfFewFrames(samples, 0.98);
  ASSERT_EQ(few.eigenvalues.size(), 30);
  for (int i = 0; i < 30; ++i) EXPECT_NEAR(few.eigenvalues[i], full.eigenvalues[i], 1e-9) << i;
  for (int i = 11; i < 30; ++i) EXPECT_LT(few.eigenvalues[i], 1e-20);  // rank 11
  EXPECT_EQ(few.q, full.q);
  EXPECT_GT(few.q, 2);
  EXPECT_NEAR(few.explainedVariance, full.explainedVariance, 1e-12);
  EXPECT_LT((few.components - full.components).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Pca, CovarianceSummedInBlocksOfFramesFindsTheSameComponents) {
  // Frames stored row by row, as the analysis holds them, in blocks of 1000 of 20000 frames:
  // the variances of independent features (10^2, 3^2, 1 along rotated axes), and the same
  // spectrum and components as the column-major one-product route to 1e-9.
  Random random(3);
  const int frames = 20000;
  Eigen::Matrix3d rotation;
  rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> samples(frames, 3);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d axes(10 * random.normal(), 3 * random.normal(), random.normal());
    samples.row(f) = (rotation * axes + Eigen::Vector3d(5, 0, -2)).transpose();
  }
  const PcaResult blocked = principalComponents(samples, 0.98, 1000);
  EXPECT_NEAR(blocked.eigenvalues[0], 100.0, 3.0);
  EXPECT_NEAR(blocked.eigenvalues[1], 9.0, 0.3);
  EXPECT_NEAR(blocked.eigenvalues[2], 1.0, 0.05);
  ASSERT_EQ(blocked.q, 2);
  EXPECT_NEAR(std::abs(blocked.components.col(0).dot(rotation.col(0))), 1.0, 1e-3);
  const PcaResult whole = principalComponents(Eigen::MatrixXd(samples), 0.98);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(blocked.eigenvalues[i], whole.eigenvalues[i], 1e-9 * whole.eigenvalues[0]);
  EXPECT_LT((blocked.components - whole.components).cwiseAbs().maxCoeff(), 1e-9);
  // A single block is the one-product route, bit for bit.
  const PcaResult oneBlock = principalComponents(samples, 0.98, frames);
  EXPECT_TRUE(oneBlock.components == whole.components);
  EXPECT_TRUE(oneBlock.eigenvalues == whole.eigenvalues);
}

TEST(Pca, RowsReadInPlaceGiveWhatTheirCopyGives) {
  // A fold's training rows (every frame outside one run of them) read in place: the numbers of
  // the same rows copied out, bit for bit, in one block and in blocks of 700; and the
  // spectrum of the independent features (variances 16, 4, 0.25), which these rows still have.
  Random random(11);
  const int frames = 6000;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> samples(frames, 3);
  for (int f = 0; f < frames; ++f)
    samples.row(f) << 4 * random.normal() + 1, 2 * random.normal(), 0.5 * random.normal() - 3;
  std::vector<Eigen::Index> rows;
  for (int f = 0; f < frames; ++f)
    if (f < 2000 || f >= 4000) rows.push_back(f);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> copied(rows.size(), 3);
  for (std::size_t i = 0; i < rows.size(); ++i)
    copied.row(static_cast<Eigen::Index>(i)) = samples.row(rows[i]);
  // The rows read in place, as the analysis reads a fold's training samples.
  const auto ofRows = [&](const std::vector<Eigen::Index>& which, Eigen::Index block) {
    return principalComponentsOfFrames(
        static_cast<Eigen::Index>(which.size()), 3, 0.98,
        [&](Eigen::Index first, Eigen::Index n, Eigen::MatrixXd& part) {
          part.resize(n, 3);
          for (Eigen::Index i = 0; i < n; ++i)
            part.row(i) = samples.row(which[static_cast<std::size_t>(first + i)]);
        },
        block);
  };
  for (Eigen::Index block : {Eigen::Index{0}, Eigen::Index{700}}) {
    const PcaResult inPlace = ofRows(rows, block);
    const PcaResult ofCopy = principalComponents(copied, 0.98, block);
    EXPECT_TRUE(inPlace.eigenvalues == ofCopy.eigenvalues) << "block " << block;
    EXPECT_TRUE(inPlace.components == ofCopy.components) << "block " << block;
    EXPECT_EQ(inPlace.q, ofCopy.q);
    EXPECT_NEAR(inPlace.eigenvalues[0], 16.0, 0.8);
    EXPECT_NEAR(inPlace.eigenvalues[1], 4.0, 0.2);
    EXPECT_NEAR(inPlace.eigenvalues[2], 0.25, 0.015);
  }
  EXPECT_THROW(ofRows({3}, 0), InputError);
}

TEST(KMeans, SeparatesWellSeparatedClusters) {
  // Three tight blobs far apart. Started with one seed in each, Lloyd finds them; from random
  // starts it may settle in a local optimum (two seeds in one blob), which is why the poster
  // runs 1000 restarts, but every result is a fixed point: each point sits in the cluster of
  // its nearest centroid and each centroid is its members' mean.
  Random random(2);
  PointMatrix points(30, 2);
  const double centres[3][2] = {{0, 0}, {100, 0}, {0, 100}};
  for (int i = 0; i < 30; ++i)
    points.row(i) << centres[i % 3][0] + random.normal(), centres[i % 3][1] + random.normal();
  const KMeansResult seeded = kMeansFastFrom(points, {4, 3, 5});  // blobs 1, 0, 2
  EXPECT_TRUE(seeded.converged);
  for (int i = 0; i < 30; ++i)
    EXPECT_EQ(seeded.assignment[i], (i % 3 == 1) ? 0 : (i % 3 == 0) ? 1 : 2);
  int found = 0;
  for (int restart = 0; restart < 50; ++restart) {
    Random r(9, 3, static_cast<std::uint64_t>(restart));
    const KMeansResult km = kMeans(points, 3, r);
    ASSERT_TRUE(km.converged);
    for (int i = 0; i < 30; ++i) {
      int nearest = 0;
      for (int c = 1; c < 3; ++c)
        if ((points.row(i) - km.centroids.row(c)).squaredNorm() <
            (points.row(i) - km.centroids.row(nearest)).squaredNorm())
          nearest = c;
      EXPECT_EQ(km.assignment[i], nearest);
    }
    bool blobs = true;
    for (int i = 0; i < 30; ++i) blobs = blobs && km.assignment[i] == km.assignment[i % 3];
    found += blobs && std::set<int>(km.assignment.begin(), km.assignment.end()).size() == 3;
  }
  EXPECT_GE(found, 25);  // most random starts find the blobs
}

TEST(KMeans, RepresentativeIsTheMemberClosestToTheMean) {
  // One cluster on a line: 0, 1, 2, 10 -> mean 3.25 -> closest member is 2 (index 2).
  PointMatrix points(4, 1);
  points << 0, 1, 2, 10;
  const KMeansResult km = kMeansFastFrom(points, {3});
  ASSERT_EQ(km.representatives.size(), 1u);
  EXPECT_EQ(km.representatives[0], 2);
  EXPECT_NEAR(km.centroids(0, 0), 3.25, 1e-15);
  // Two clusters from starts 0 and 10: {0,1,2} and {10}; representatives 1 and 3.
  const KMeansResult two = kMeansFastFrom(points, {0, 3});
  EXPECT_EQ(two.representatives, (std::vector<int>{1, 3}));
}

TEST(KMeans, AnEmptyClusterTakesTheWorstServedPointAndTheDonorMeanLosesIt) {
  // Points 0, 1, 2 and 10 on a line; starts at 0, 1 and 2 (centroids 0, 1, 2). Iteration 1:
  // {0}, {1}, {2, 10} -> means 0, 1, 6. Iteration 2: 2 goes to 1's cluster (|2-1| < |2-6|)
  // -> {0}, {1, 2}, {10} -> means 0, 1.5, 10, then stable.
  PointMatrix line(4, 1);
  line << 0, 1, 2, 10;
  const KMeansResult km = kMeansFastFrom(line, {0, 1, 2});
  EXPECT_EQ(km.assignment, (std::vector<int>{0, 1, 1, 2}));
  EXPECT_DOUBLE_EQ(km.centroids(1, 0), 1.5);
  // Now a start that empties a cluster: two seeds on the same value (rows 0 and 1 are both 0).
  PointMatrix twins(4, 1);
  twins << 0, 0, 5, 9;
  // Seeds rows 0, 1 (both 0) and 2: row 1 ties to cluster 0, cluster 1 is empty. The point
  // worst served is 9 (cluster 2, mean (5+9)/2 = 7, distance 2 from... its own centroid 5 at
  // assignment time: distance 16). It moves to cluster 1 and cluster 2 keeps 5: the means must
  // be 0, 9, 5 and not the donor's stale (5 + 9) / 1.
  const KMeansResult r = kMeansFastFrom(twins, {0, 1, 2});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.assignment, (std::vector<int>{0, 0, 2, 1}));
  EXPECT_DOUBLE_EQ(r.centroids(1, 0), 9.0);
  EXPECT_DOUBLE_EQ(r.centroids(2, 0), 5.0);
}

TEST(KMeans, DuplicateRowsAndKAboveTheDistinctRowsStillConverge) {
  PointMatrix rows(6, 2);
  rows << 0, 0, 0, 0, 1, 0, 0, 1, 1, 1, 2, 2;
  const KMeansResult km = kMeansFastFrom(rows, {0, 1, 2, 3, 4, 5});
  EXPECT_TRUE(km.converged);
  EXPECT_LT(km.iterations, 5);
  // The two identical rows share a cluster; the sixth cluster stays empty: no representative.
  EXPECT_EQ(km.assignment[0], km.assignment[1]);
  EXPECT_EQ(std::count(km.representatives.begin(), km.representatives.end(), -1), 1);
}

TEST(KMeans, DrawDistinctGivesDistinctIndicesAndIsReproducible) {
  Random a(5, 1, 2), b(5, 1, 2);
  const auto x = drawDistinct(100, 40, a), y = drawDistinct(100, 40, b);
  EXPECT_EQ(x, y);
  EXPECT_EQ(std::set<int>(x.begin(), x.end()).size(), 40u);
}

TEST(Pfa, EitherMarkerOfAPairBringsInBoth) {
  // Markers 0 and 1 are a pair (group 0), marker 2 and marker 3 are midline (groups 1, 2).
  FeatureGroups groups;
  groups.groupCount = 3;
  groups.groupOfFeature = {0, 0, 0, 0, 0, 0, 1, 1, 1, 2, 2, 2};
  // Representatives: the y feature of marker 1 only, and the z feature of marker 2.
  EXPECT_EQ(selectedGroups({4, 8}, groups), (std::vector<int>{0, 1}));
  // Two features of the same marker count once; -1 (a cluster without members) is skipped.
  EXPECT_EQ(selectedGroups({9, 10, -1}, groups), (std::vector<int>{2}));
}

TEST(Pfa, RestartIsAFunctionOfSeedKAndRestartIndex) {
  Random random(8);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(12, 3);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 3; ++j) rows(i, j) = random.normal();
  FeatureGroups groups;
  groups.groupCount = 4;
  for (int f = 0; f < 12; ++f) groups.groupOfFeature.push_back(f / 3);
  // The same (seed, k, r) always gives the same selection, and it equals k-means started from
  // the rows that generator draws.
  const auto a = pfaRestart(rows, groups, 3, 17, 5, 300);
  EXPECT_EQ(a, pfaRestart(rows, groups, 3, 17, 5, 300));
  Random same(17, 3, 5);
  const KMeansResult km = kMeansFastFrom(rows, drawDistinct(12, 3, same));
  EXPECT_EQ(a, selectedGroups(km.representatives, groups));
}

TEST(Pfa, MostStableRestartHasTheHighestSumOfGroupFrequencies) {
  const std::vector<std::vector<int>> selections = {{0, 1}, {0, 2}, {1, 2}, {0, 1}};
  std::vector<int> count(3, 0);
  for (const auto& s : selections)
    for (int g : s) ++count[g];
  // counts: g0 = 3, g1 = 3, g2 = 2 -> sums 6, 5, 5, 6 -> restart 0 (lowest index of the tie).
  long long score = 0;
  EXPECT_EQ(mostStableRestart(selections, count, &score), 0);
  EXPECT_EQ(score, 6);
  const std::vector<std::vector<int>> other = {{2}, {0, 1, 2}};
  EXPECT_EQ(mostStableRestart(other, count), 1);
}

TEST(Pfa, SweepIsIdenticalForAnyThreadCount) {
  Random random(4);
  Eigen::MatrixXd components(30, 4);
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 4; ++j) components(i, j) = random.normal();
  FeatureGroups groups;
  groups.groupCount = 6;  // ten markers: 5 groups of pairs... simply 5 features per group
  for (int f = 0; f < 30; ++f) groups.groupOfFeature.push_back(f / 5);
  PfaOptions one;
  one.restarts = 64;
  one.threads = 1;
  PfaOptions two = one;
  two.threads = 2;
  const PfaSweep a = runPfa(components, groups, one), b = runPfa(components, groups, two);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t s = 0; s < a.steps.size(); ++s) {
    EXPECT_EQ(a.steps[s].groupCount, b.steps[s].groupCount);
    EXPECT_EQ(a.steps[s].stableGroups, b.steps[s].stableGroups);
    EXPECT_EQ(a.steps[s].stableRestart, b.steps[s].stableRestart);
  }
  // The sweep stops at the first k whose stable set holds every group.
  EXPECT_TRUE(a.complete);
  EXPECT_EQ(static_cast<int>(a.steps.back().stableGroups.size()), groups.groupCount);
  for (std::size_t s = 0; s + 1 < a.steps.size(); ++s)
    EXPECT_LT(static_cast<int>(a.steps[s].stableGroups.size()), groups.groupCount);
}
