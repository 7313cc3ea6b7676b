// The greedy selector against exhaustive search of every subset, on small least-squares
// problems built here with Eigen (sharing no code with the selector or the weight solver).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <iterator>
#include <limits>
#include <numeric>

#include "core/selection/greedy.h"
#include "core/selection/random_layouts.h"
#include "core/util/random.h"

namespace markerlab {
namespace {

// A problem of the selector's shape: units of 1 or 2 "markers", each marker 3 rows of a
// design matrix; the error of a set is the mean squared difference between the weights its
// rows give (ridge least squares) and the weights of all rows.
struct Problem {
  std::vector<int> sizes;
  std::vector<std::vector<int>> rowsOfUnit;
  Eigen::MatrixXd design;   // rows x shapes
  Eigen::MatrixXd samples;  // frames x rows
  Eigen::MatrixXd complete;

  Eigen::MatrixXd weights(const std::vector<int>& units) const {
    std::vector<int> rows;
    for (int u : units) rows.insert(rows.end(), rowsOfUnit[u].begin(), rowsOfUnit[u].end());
    Eigen::MatrixXd b(rows.size(), design.cols());
    Eigen::MatrixXd d(samples.rows(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      b.row(static_cast<Eigen::Index>(i)) = design.row(rows[i]);
      d.col(static_cast<Eigen::Index>(i)) = samples.col(rows[i]);
    }
    const Eigen::MatrixXd gram =
        b.transpose() * b + 1e-3 * Eigen::MatrixXd::Identity(design.cols(), design.cols());
    return (gram.ldlt().solve(b.transpose() * d.transpose())).transpose();
  }
  double error(const std::vector<int>& units) const {
    return (weights(units) - complete).squaredNorm() / static_cast<double>(complete.size());
  }
};

Problem makeProblem(int units, std::uint64_t seed) {
  Random random(seed, 7, 11);
  Problem p;
  int rows = 0;
  for (int u = 0; u < units; ++u) {
    const int size = random.uniform() < 0.6 ? 2 : 1;
    p.sizes.push_back(size);
    std::vector<int> r;
    for (int i = 0; i < 3 * size; ++i) r.push_back(rows++);
    p.rowsOfUnit.push_back(r);
  }
  const int shapes = 6, frames = 40;
  p.design.resize(rows, shapes);
  for (int i = 0; i < rows; ++i)
    for (int s = 0; s < shapes; ++s)
      // Some rows see a shape strongly, most weakly: selection matters.
      p.design(i, s) = random.normal() * (random.uniform() < 0.3 ? 3.0 : 0.3);
  Eigen::MatrixXd truth(frames, shapes);
  for (int f = 0; f < frames; ++f)
    for (int s = 0; s < shapes; ++s) truth(f, s) = random.uniform();
  p.samples = truth * p.design.transpose();
  for (int f = 0; f < frames; ++f)
    for (int i = 0; i < rows; ++i) p.samples(f, i) += 0.2 * random.normal();
  std::vector<int> all(units);
  std::iota(all.begin(), all.end(), 0);
  p.complete = p.weights(all);
  return p;
}

int markersOf(const std::vector<int>& set, const std::vector<int>& sizes) {
  int n = 0;
  for (int u : set) n += sizes[u];
  return n;
}

TEST(Greedy, MatchesExhaustiveSearchMostlyAndNeverLosesToPlainElimination) {
  int cases = 0, optimal = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const int units = 6 + static_cast<int>(seed % 5);  // 7 .. 10 units
    const Problem p = makeProblem(units, seed);
    const UnitSetError error = [&](const std::vector<int>& set, const std::vector<int>&) {
      return p.error(set);
    };
    GreedyOptions options;
    options.threads = 2;
    const GreedyPath path = greedySelection(p.sizes, error, options);
    for (int c = 1; c < units; ++c) {
      ASSERT_EQ(static_cast<int>(path.chosen[c].size()), c);
      const int markers = markersOf(path.eliminated[c], p.sizes);
      EXPECT_EQ(markersOf(path.chosen[c], p.sizes), markers) << "seed " << seed << " c " << c;
      // The reported errors are the problem's own.
      EXPECT_DOUBLE_EQ(path.chosenError[c], p.error(path.chosen[c]));
      EXPECT_LE(path.chosenError[c], path.eliminatedError[c]) << "seed " << seed << " c " << c;
      // The best of every subset with the same units and markers.
      double best = std::numeric_limits<double>::infinity();
      for (unsigned mask = 1; mask < (1u << units); ++mask) {
        std::vector<int> set;
        for (int u = 0; u < units; ++u)
          if (mask >> u & 1u) set.push_back(u);
        if (static_cast<int>(set.size()) != c || markersOf(set, p.sizes) != markers) continue;
        best = std::min(best, p.error(set));
      }
      EXPECT_GE(path.chosenError[c], best * (1 - 1e-12));
      ++cases;
      optimal += path.chosenError[c] <= best * (1 + 1e-12);
    }
  }
  // Measured: 81 of the 83 (problem, count) cases reach the optimum.
  EXPECT_GE(optimal, cases * 9 / 10) << optimal << " of " << cases;
}

TEST(Greedy, AMisleadingScreenNeverMakesACountWorseThanPlainElimination) {
  // The screen ranks candidates by the error times up to +-50 % noise (a hash of the set): the
  // error alone must decide, and the reported errors must be the error's own.
  const Problem p = makeProblem(10, 5);
  const UnitSetError error = [&](const std::vector<int>& set, const std::vector<int>&) {
    return p.error(set);
  };
  const UnitSetError screen = [&](const std::vector<int>& set, const std::vector<int>&) {
    std::uint64_t h = 1469598103934665603ULL;
    for (int u : set) h = (h ^ static_cast<std::uint64_t>(u)) * 1099511628211ULL;
    return p.error(set) * (0.5 + static_cast<double>(h % 1000) / 1000.0);
  };
  GreedyOptions options;
  options.verifyTop = 2;
  const GreedyPath path = greedySelection(p.sizes, error, options, nullptr, 0.0, 1.0, &screen);
  EXPECT_GT(path.screenEvaluations, 0);
  for (int c = 1; c < 10; ++c) {
    EXPECT_DOUBLE_EQ(path.chosenError[c], p.error(path.chosen[c]));
    EXPECT_DOUBLE_EQ(path.eliminatedError[c], p.error(path.eliminated[c]));
    EXPECT_LE(path.chosenError[c], path.eliminatedError[c]);
  }
}

TEST(Greedy, TheSetAJudgedSetIsNearIsAtMostOneSwapAway) {
  // The error may start its work from `near` (the analysis starts the bounded solves from its
  // active sets): that only pays when near is a unit or a swap away, and the reported errors
  // stay the error's own.
  const Problem p = makeProblem(10, 3);
  std::atomic<int> judged{0}, withNear{0}, far{0};
  const UnitSetError error = [&](const std::vector<int>& set, const std::vector<int>& near) {
    ++judged;
    if (!near.empty()) {
      ++withNear;
      std::vector<int> only;
      std::set_symmetric_difference(set.begin(), set.end(), near.begin(), near.end(),
                                    std::back_inserter(only));
      if (only.empty() || only.size() > 2) ++far;
    }
    return p.error(set);
  };
  GreedyOptions options;
  options.threads = 2;
  const GreedyPath path = greedySelection(p.sizes, error, options);
  EXPECT_EQ(far.load(), 0);
  EXPECT_GT(withNear.load(), judged.load() * 9 / 10) << withNear << " of " << judged;
  for (int c = 1; c < 10; ++c) EXPECT_DOUBLE_EQ(path.chosenError[c], p.error(path.chosen[c]));
}

TEST(Greedy, OutputDoesNotDependOnTheThreadCount) {
  const Problem p = makeProblem(10, 99);
  const UnitSetError error = [&](const std::vector<int>& set, const std::vector<int>&) {
    return p.error(set);
  };
  GreedyOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const GreedyPath a = greedySelection(p.sizes, error, one);
  const GreedyPath b = greedySelection(p.sizes, error, three);
  EXPECT_EQ(a.chosen, b.chosen);
  EXPECT_EQ(a.eliminated, b.eliminated);
}

TEST(Greedy, PlainEliminationDropsTheLeastUsefulUnitFirst) {
  // Hand-made: the error is the summed "value" of the units left out; elimination must drop
  // the units in increasing value.
  const std::vector<int> sizes = {1, 1, 1, 1};
  const std::vector<double> value = {4.0, 1.0, 3.0, 2.0};
  const UnitSetError error = [&](const std::vector<int>& set, const std::vector<int>&) {
    double e = 0.0;
    for (int u = 0; u < 4; ++u)
      if (!std::binary_search(set.begin(), set.end(), u)) e += value[u];
    return e;
  };
  GreedyOptions options;
  options.forwardUnits = 0;
  const GreedyPath path = greedySelection(sizes, error, options);
  EXPECT_EQ(path.eliminated[3], (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(path.eliminated[2], (std::vector<int>{0, 2}));
  EXPECT_EQ(path.eliminated[1], (std::vector<int>{0}));
  EXPECT_DOUBLE_EQ(path.eliminatedError[1], 6.0);
}

TEST(RandomLayouts, HaveExactlyTheMarkersAskedForAndRepeatWithTheSeed) {
  const std::vector<int> sizes = {2, 2, 1, 2, 1, 2, 2, 1};
  for (int markers = 1; markers <= 13; ++markers) {
    const auto layouts = randomUnitLayouts(sizes, markers, 50, 5);
    ASSERT_EQ(layouts.size(), 50u) << markers;
    for (const auto& l : layouts) {
      EXPECT_EQ(markersOf(l, sizes), markers);
      EXPECT_TRUE(std::is_sorted(l.begin(), l.end()));
      EXPECT_EQ(std::adjacent_find(l.begin(), l.end()), l.end());
    }
    EXPECT_EQ(layouts, randomUnitLayouts(sizes, markers, 50, 5));
  }
  // Different seeds draw different layouts.
  EXPECT_NE(randomUnitLayouts(sizes, 7, 20, 5), randomUnitLayouts(sizes, 7, 20, 6));
}

TEST(RandomLayouts, EveryUnitIsDrawnAboutEquallyOften) {
  const std::vector<int> sizes(10, 1);
  std::vector<int> hits(10, 0);
  for (const auto& l : randomUnitLayouts(sizes, 3, 3000, 1))
    for (int u : l) ++hits[u];
  // 3000 draws of 3 of 10: 900 each; a binomial's sd is about 25.
  for (int h : hits) EXPECT_NEAR(h, 900, 100);
}

TEST(Quantile, InterpolatesBetweenOrderStatisticsAsNumpyDoes) {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.1), 1.3);
  EXPECT_DOUBLE_EQ(quantile(v, 0.9), 3.7);
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({7.0}, 0.1), 7.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

}  // namespace
}  // namespace markerlab
