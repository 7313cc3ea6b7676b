// Micro-benchmarks of the inner loops: k-means restarts of PFA (fast path against the
// straightforward Lloyd kept as the baseline, ratio measured in the same run), one frame's
// weights per solver mode, C3D reading, and the head morph. The full analysis is timed by
// `markerlab-cli bench`. Figures are never asserted anywhere.
#include <benchmark/benchmark.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>

#include "core/animation/detail/box_qp.h"
#include "core/selection/detail/kmeans_workspace.h"
#include "core/selection/kmeans.h"
#include "core/selection/pfa.h"
#include "core/util/random.h"
#include "core/util/simd.h"
#include "core/animation/weight_solver.h"
#include "io/c3d_reader.h"
#include "io/machine_info.h"
#include "tests/reference/box_qp_reference.h"
#include "tests/reference/kmeans_reference.h"
#if __has_include("core/animation/head_model.h")
#include "core/animation/head_model.h"
#define MARKERLAB_HAVE_HEAD_MORPH 1
#endif

using namespace markerlab;

namespace {

// Orthonormal columns: the rows of a PCA eigenvector matrix, as PFA clusters them.
PointMatrix eigenvectorRows(int n, int q, std::uint64_t seed) {
  Random random(seed);
  Eigen::MatrixXd g(n, q);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < q; ++j) g(i, j) = random.normal();
  const Eigen::MatrixXd u =
      Eigen::HouseholderQR<Eigen::MatrixXd>(g).householderQ() * Eigen::MatrixXd::Identity(n, q);
  return u;
}

double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The CPU-time ratio of `run` on the `slower` path against the `faster` one, the fastest of
// three alternating passes each, in this run (0 where the CPU lacks either). The benchmark
// itself runs on the default path (the widest the CPU has).
template <typename Run>
double pathSpeedup(SimdPath slower, SimdPath faster, Run run) {
  if (!simdSupported(slower) || !simdSupported(faster)) return 0.0;
  const SimdPath before = simdPath();
  double slow = 1e300, fast = 1e300;
  for (int pass = 0; pass < 3; ++pass) {
    setSimdPath(slower);
    const double t0 = threadSeconds();
    run();
    const double t1 = threadSeconds();
    setSimdPath(faster);
    run();
    const double t2 = threadSeconds();
    slow = std::min(slow, t1 - t0);
    fast = std::min(fast, t2 - t1);
  }
  setSimdPath(before);
  return slow / fast;
}

// The CPU-time ratio of `slower` against `faster` in this run, the fastest of five alternating
// passes each.
template <typename Slower, typename Faster>
double speedup(Slower slower, Faster faster) {
  double slow = 1e300, fast = 1e300;
  for (int pass = 0; pass < 5; ++pass) {
    const double t0 = threadSeconds();
    slower();
    const double t1 = threadSeconds();
    faster();
    const double t2 = threadSeconds();
    slow = std::min(slow, t1 - t0);
    fast = std::min(fast, t2 - t1);
  }
  return slow / fast;
}

template <typename Run>
double avx2OverSse2(Run run) {
  return pathSpeedup(SimdPath::Sse2, SimdPath::Avx2, run);
}

std::vector<int> startOf(int n, int k, int restart) {
  Random random(1, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(restart));
  return drawDistinct(n, k, random);
}

// Features n (3 per face marker), PCA dimensions q, clusters k; one restart per iteration.
void kMeansLloyd(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), q = static_cast<int>(state.range(1)),
            k = static_cast<int>(state.range(2));
  const PointMatrix rows = eigenvectorRows(n, q, 1);
  int restart = 0;
  for (auto _ : state) benchmark::DoNotOptimize(reference::lloyd(rows, startOf(n, k, restart++)));
  state.SetItemsProcessed(state.iterations());
}

void kMeansFast(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), q = static_cast<int>(state.range(1)),
            k = static_cast<int>(state.range(2));
  const PointMatrix rows = eigenvectorRows(n, q, 1);
  KMeansWorkspace workspace;
  KMeansResult result;
  int restart = 0;
  for (auto _ : state) {
    const std::vector<int> start = startOf(n, k, restart++);
    kMeansFastFrom(rows, start.data(), k, {}, workspace, result);
    benchmark::DoNotOptimize(result.representatives.data());
  }
  state.SetItemsProcessed(state.iterations());
  // The ratio, measured here on the same restarts for both, so that it is one run's figure;
  // thread CPU time, so that other processes on the machine do not enter it.
  const int runs = 30;
  const double t0 = threadSeconds();
  for (int r = 0; r < runs; ++r) benchmark::DoNotOptimize(reference::lloyd(rows, startOf(n, k, r)));
  const double t1 = threadSeconds();
  for (int r = 0; r < runs; ++r) {
    const std::vector<int> start = startOf(n, k, r);
    kMeansFastFrom(rows, start.data(), k, {}, workspace, result);
    benchmark::DoNotOptimize(result.representatives.data());
  }
  const double t2 = threadSeconds();
  state.counters["x_vs_lloyd"] = (t1 - t0) / (t2 - t1);
  auto fastRuns = [&] {
    for (int r = 0; r < runs; ++r) {
      const std::vector<int> start = startOf(n, k, r);
      kMeansFastFrom(rows, start.data(), k, {}, workspace, result);
      benchmark::DoNotOptimize(result.representatives.data());
    }
  };
  state.counters["avx2_x"] = avx2OverSse2(fastRuns);
  state.counters["avx512_x"] = pathSpeedup(SimdPath::Avx2, SimdPath::Avx512, fastRuns);
}

void kMeansArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "q", "k"})
      ->ArgsProduct({{120, 210, 600}, {10, 30, 60}, {10, 40, 100}})
      ->Unit(benchmark::kMicrosecond)
      ->MinTime(0.05);
}
BENCHMARK(kMeansLloyd)->Apply(kMeansArgs);
BENCHMARK(kMeansFast)->Apply(kMeansArgs);

// A whole PFA restart as the analysis runs it (draw, fast k-means, features -> groups);
// q = 4 is the virtual actors' PCA dimension.
void pfaRestartBench(benchmark::State& state) {
  const int n = 198, q = static_cast<int>(state.range(0)), k = static_cast<int>(state.range(1));
  const PointMatrix rows = eigenvectorRows(n, q, 1);
  FeatureGroups groups;
  groups.groupCount = n / 3;
  for (int f = 0; f < n; ++f) groups.groupOfFeature.push_back(f / 3);
  int restart = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pfaRestart(rows, groups, k, 1, restart++, 300));
  state.SetItemsProcessed(state.iterations());
  auto restarts = [&] {
    for (int r = 0; r < 100; ++r) benchmark::DoNotOptimize(pfaRestart(rows, groups, k, 1, r, 300));
  };
  state.counters["avx2_x"] = avx2OverSse2(restarts);
  state.counters["avx512_x"] = pathSpeedup(SimdPath::Avx2, SimdPath::Avx512, restarts);
}
BENCHMARK(pfaRestartBench)
    ->ArgNames({"q", "k"})
    ->ArgsProduct({{4, 10}, {5, 20, 60}})
    ->Unit(benchmark::kMicrosecond);

// The frames of a take of `markers` markers x 50 shapes, per solver mode, solved as the
// analysis solves them: SetWeightSolver::solveFrames over the take (warm start from frame to
// frame, and from the last frame to the first of the next pass). Items = frames.
void weightSolve(benchmark::State& state) {
  const auto mode = static_cast<SolverMode>(state.range(0));
  const int markers = static_cast<int>(state.range(1)), shapes = 50;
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
  RowMajorMatrix take(frames, 3 * markers);
  for (int f = 0; f < frames; ++f) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(shapes);
    for (int s = 0; s < shapes; s += 7) w[s] = 0.5 + 0.5 * std::sin(0.05 * f + s);
    Eigen::VectorXd d = basis * w;
    for (int i = 0; i < d.size(); ++i) d[i] += 0.2 * random.normal();
    displacements.push_back(d);
    take.row(f) = d.transpose();
  }
  const std::vector<char> valid(frames, 1);
  RowMajorMatrix weights;
  for (auto _ : state) {
    set.solveFrames(take, valid, weights);
    benchmark::DoNotOptimize(weights.data());
  }
  state.SetItemsProcessed(state.iterations() * frames);
  state.SetLabel(toString(mode));
  auto take256 = [&] {
    set.solveFrames(take, valid, weights);
    benchmark::DoNotOptimize(weights.data());
  };
  state.counters["avx2_x"] = avx2OverSse2(take256);
  state.counters["avx512_x"] = pathSpeedup(SimdPath::Avx2, SimdPath::Avx512, take256);
  // The ratio against SetWeightSolver::solve frame by frame in the same run: what solving the
  // frames in blocks buys.
  Eigen::VectorXd w(shapes);
  state.counters["x_vs_frame"] = speedup(
      [&] {
        for (int g = 0; g < frames; ++g) {
          set.solve(displacements[g].data(), w.data());
          benchmark::DoNotOptimize(w.data());
        }
      },
      take256);
  // The ratio against the straightforward solve of the same frames in the same run: B^T d by
  // Eigen's row products, a fresh factorisation at every step (tests/reference, no cache),
  // the warm start carried from frame to frame. The set solver goes on from where the loop
  // above left it, as in a long take.
  if (mode == SolverMode::Unconstrained) return;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Identity(shapes, shapes) * solver.ridge();
  for (int m : all) gram += solver.markerGram(m);
  reference::StraightforwardBoxQp plain(shapes);
  Eigen::VectorXd wPlain = Eigen::VectorXd::Zero(shapes), c(shapes);
  std::vector<signed char> statePlain(shapes, -1);
  state.counters["x_vs_plain"] = speedup(
      [&] {
        for (int g = 0; g < frames; ++g) {
          c.setZero();
          for (int r = 0; r < basis.rows(); ++r)
            c.noalias() += solver.basis().row(r).transpose() * displacements[g][r];
          plain.solve(gram, c, solver.lowerBound(), solver.upperBound(), wPlain, statePlain);
          benchmark::DoNotOptimize(wPlain.data());
        }
      },
      take256);
}
BENCHMARK(weightSolve)
    ->ArgNames({"mode", "markers"})
    ->ArgsProduct({{static_cast<int>(SolverMode::Unconstrained),
                    static_cast<int>(SolverMode::NonNegative),
                    static_cast<int>(SolverMode::Bounded)},
                   {70, 150, 300}});

// C3D reading: the virtual actor A's calibration take (skipped without the shared data).
void c3dRead(benchmark::State& state) {
  const char* env = std::getenv("MARKERLAB_DATA");
  const std::filesystem::path data =
      env ? std::filesystem::path(env)
          : std::filesystem::path(MARKERLAB_SOURCE_DIR) / ".." / "shared" / "data";
  const auto file = data / "virtual-actors" / "A" / "calibration.c3d";
  if (!std::filesystem::exists(file)) {
    state.SkipWithError(("no " + file.string()).c_str());
    return;
  }
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(file));
  for (auto _ : state) benchmark::DoNotOptimize(readC3d(file));
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(c3dRead)->Unit(benchmark::kMillisecond);

// The head morph, 11k vertices x 50 shapes: out = neutral + sum_s w_s (shape_s - neutral).
Scans syntheticHead(int vertices, int shapes) {
  Random random(3);
  Scans scans;
  scans.neutral.resize(vertices, 3);
  for (int v = 0; v < vertices; ++v)
    for (int a = 0; a < 3; ++a) scans.neutral(v, a) = 100.0 * random.uniform();
  for (int s = 0; s < shapes; ++s) {
    scans.shapeNames.push_back("shape" + std::to_string(s));
    VertexMatrix shape = scans.neutral;
    for (int v = 0; v < vertices; ++v)
      for (int a = 0; a < 3; ++a) shape(v, a) += random.normal();
    scans.shapes.push_back(std::move(shape));
  }
  return scans;
}

Eigen::VectorXd morphWeights(int shapes, int frame) {
  Eigen::VectorXd w(shapes);
  for (int s = 0; s < shapes; ++s) w[s] = 0.5 + 0.5 * std::sin(0.1 * frame + s);
  return w;
}

// The straightforward loop over shapes and vertices: the baseline.
void morphNaive(benchmark::State& state) {
  const Scans scans = syntheticHead(11000, 50);
  VertexMatrix out(scans.vertexCount(), 3);
  int frame = 0;
  for (auto _ : state) {
    const Eigen::VectorXd w = morphWeights(50, frame++);
    out = scans.neutral;
    for (int s = 0; s < 50; ++s)
      for (int v = 0; v < scans.vertexCount(); ++v)
        for (int a = 0; a < 3; ++a)
          out(v, a) += w[s] * (scans.shapes[s](v, a) - scans.neutral(v, a));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(morphNaive)->Unit(benchmark::kMillisecond);

#ifdef MARKERLAB_HAVE_HEAD_MORPH
// The GUI's HeadMorph: one matrix-vector product over precomputed deltas.
void morphDeltaMatrix(benchmark::State& state) {
  const Scans scans = syntheticHead(11000, 50);
  const HeadMorph morph(scans);
  VertexMatrix out(scans.vertexCount(), 3);
  int frame = 0;
  for (auto _ : state) {
    morph.apply(morphWeights(50, frame++), out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(morphDeltaMatrix)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

// Google Benchmark's own context names the cores and caches, not the CPU or the SIMD path the
// kernels took: both go with every table.
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("machine", markerlab::describeMachine(0));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
