// Micro-benchmarks of the inner loops: one k-means restart of PFA and one frame's weights.
// The full analysis is timed by `markerlab-cli bench`.
#include <benchmark/benchmark.h>

#include "core/kmeans.h"
#include "core/pfa.h"
#include "core/random.h"
#include "core/weight_solver.h"

using namespace markerlab;

namespace {

PointMatrix randomRows(int n, int q, std::uint64_t seed) {
  Random random(seed);
  PointMatrix rows(n, q);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < q; ++j) rows(i, j) = random.normal();
  return rows;
}

// Features n (3 per face marker), PCA dimensions q, clusters k.
void kMeansRestart(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), q = static_cast<int>(state.range(1)),
            k = static_cast<int>(state.range(2));
  const PointMatrix rows = randomRows(n, q, 1);
  FeatureGroups groups;
  groups.groupCount = n / 3;
  for (int f = 0; f < n; ++f) groups.groupOfFeature.push_back(f / 3);
  int restart = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pfaRestart(rows, groups, k, 1, restart++, 300));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(kMeansRestart)
    ->ArgsProduct({{120, 210, 600}, {10, 30, 60}, {10, 40, 100}})
    ->Unit(benchmark::kMicrosecond);

// One frame of 70 markers x 50 shapes, per solver mode, solved in sequence as in a take.
void weightSolve(benchmark::State& state) {
  const auto mode = static_cast<SolverMode>(state.range(0));
  const int markers = 70, shapes = 50;
  Random random(2);
  Eigen::MatrixXd basis(3 * markers, shapes);
  for (int i = 0; i < basis.rows(); ++i)
    for (int j = 0; j < shapes; ++j) basis(i, j) = random.normal() * (j % 5 + 1);
  const WeightSolver solver(basis, mode);
  std::vector<int> all(markers);
  for (int i = 0; i < markers; ++i) all[i] = i;
  SetWeightSolver set(solver, all);
  // A smooth performance with a few active shapes and noise.
  const int frames = 256;
  std::vector<Eigen::VectorXd> displacements;
  for (int f = 0; f < frames; ++f) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(shapes);
    for (int s = 0; s < shapes; s += 7) w[s] = 0.5 + 0.5 * std::sin(0.05 * f + s);
    Eigen::VectorXd d = basis * w;
    for (int i = 0; i < d.size(); ++i) d[i] += 0.2 * random.normal();
    displacements.push_back(d);
  }
  Eigen::VectorXd w(shapes);
  int f = 0;
  for (auto _ : state) {
    set.solve(displacements[f].data(), w.data());
    benchmark::DoNotOptimize(w.data());
    f = (f + 1) % frames;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(toString(mode));
}
BENCHMARK(weightSolve)
    ->Arg(static_cast<int>(SolverMode::Unconstrained))
    ->Arg(static_cast<int>(SolverMode::NonNegative))
    ->Arg(static_cast<int>(SolverMode::Bounded));

}  // namespace

BENCHMARK_MAIN();
