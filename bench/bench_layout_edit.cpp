// The hand-edited set's score on the virtual actors (issue 12, item 1 asks for it within
// 100 ms of a click): what the desktop tool's scoring thread does after every change, for
// actor A with the tool's defaults (2 folds, 100 random layouts per size). A click that brings
// the set to a size scored before costs the set's own evaluations; one that reaches a new size
// also judges that size's random layouts once (LayoutScorer keeps them). Needs
// $MARKERLAB_DATA/virtual-actors; skipped without it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include "core/study/analysis.h"
#include "core/study/layout_score.h"
#include "io/study_io.h"

using namespace markerlab;

namespace {

struct VirtualActor {
  Study study;
  AnalysisParameters parameters = AnalysisParameters::toolDefaults();
  ActorAnalysis prepared;
  std::vector<std::vector<int>> units;  // face-marker indices of each pair or midline marker
};

const VirtualActor* virtualActor() {
  static std::optional<VirtualActor> actor;
  static bool tried = false;
  if (tried) return actor ? &*actor : nullptr;
  tried = true;
  const char* data = std::getenv("MARKERLAB_DATA");
  const std::filesystem::path path = std::filesystem::path(data ? data : "/work/shared/data") /
                                     "virtual-actors/virtual.study.json";
  if (!std::filesystem::exists(path)) return nullptr;
  actor.emplace();
  actor->study = readStudy(path);
  actor->prepared = prepareActor(actor->study.actors.front(), actor->parameters);
  const Layout& layout = actor->study.actors.front().layout;
  for (const MarkerGroup& g : layout.faceGroups()) {
    std::vector<int> unit;
    for (int m : g.markers)
      for (std::size_t i = 0; i < actor->prepared.faceMarkerLayoutIndex.size(); ++i)
        if (actor->prepared.faceMarkerLayoutIndex[i] == m) unit.push_back(static_cast<int>(i));
    actor->units.push_back(unit);
  }
  return &*actor;
}

// The first `units` selection units, and one more in place of the last.
std::vector<int> setOfUnits(const VirtualActor& a, int units, bool swapLast) {
  std::vector<int> set;
  for (int u = 0; u < units; ++u) {
    const auto& unit = a.units[static_cast<std::size_t>(swapLast && u == units - 1 ? units : u)];
    set.insert(set.end(), unit.begin(), unit.end());
  }
  std::sort(set.begin(), set.end());
  return set;
}

// A click that swaps one unit for another of the same size: the random layouts are known.
void editedSetScoreKnownSize(benchmark::State& state) {
  const VirtualActor* a = virtualActor();
  if (!a) return state.SkipWithError("no virtual actors under $MARKERLAB_DATA");
  LayoutScorer scorer(a->study.actors.front(), a->prepared, a->parameters);
  const std::vector<int> sets[2] = {setOfUnits(*a, 16, false), setOfUnits(*a, 16, true)};
  scorer.score(sets[0]);  // the size's random layouts judged once
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(scorer.score(sets[++i % 2]));
  state.counters["markers"] = static_cast<double>(sets[0].size());
}
BENCHMARK(editedSetScoreKnownSize)->Unit(benchmark::kMillisecond)->UseRealTime();

// A click that reaches a size not scored before: the random layouts of the size are judged.
void editedSetScoreNewSize(benchmark::State& state) {
  const VirtualActor* a = virtualActor();
  if (!a) return state.SkipWithError("no virtual actors under $MARKERLAB_DATA");
  const std::vector<int> set = setOfUnits(*a, 16, false);
  for (auto _ : state) {
    LayoutScorer scorer(a->study.actors.front(), a->prepared, a->parameters);
    benchmark::DoNotOptimize(scorer.score(set));
  }
  state.counters["markers"] = static_cast<double>(set.size());
}
BENCHMARK(editedSetScoreNewSize)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
