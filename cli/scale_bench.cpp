#include "scale_bench.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "arguments.h"
#include "core/selection/kmeans.h"
#include "core/util/error.h"
#include "core/util/parallel.h"
#include "core/util/random.h"
#include "core/util/simd.h"
#include "io/machine_info.h"

namespace markerlab::cli {

void extendTake(Take& take, int frames) {
  const int original = take.frameCount();
  if (original < 1) return;
  FrameMatrix extended(frames, take.positionsMm.cols());
  for (int f = 0; f < frames; ++f) {
    const int period = original > 1 ? 2 * (original - 1) : 1;
    const int phase = f % period;
    extended.row(f) = take.positionsMm.row(phase < original ? phase : period - phase);
  }
  take.positionsMm = std::move(extended);
}

namespace {

int columnOf(const Take& take, const std::string& name) {
  for (int m = 0; m < take.markerCount(); ++m)
    if (take.markerNames[m] == name) return m;
  throw InputError("take " + take.source + " has no marker '" + name + "'");
}

// One new marker: weights over source markers (names), the same in every take.
struct Blend {
  std::string name;
  std::vector<std::string> sources;
  std::vector<double> weights;
};

void addBlends(Take& take, const std::vector<Blend>& blends) {
  const int frames = take.frameCount();
  const int old = take.markerCount();
  FrameMatrix wider(frames, 3 * (old + static_cast<int>(blends.size())));
  wider.leftCols(3 * old) = take.positionsMm;
  for (std::size_t b = 0; b < blends.size(); ++b) {
    auto column = wider.middleCols(3 * (old + static_cast<int>(b)), 3);
    column.setZero();
    for (std::size_t s = 0; s < blends[b].sources.size(); ++s)
      column += blends[b].weights[s] *
                take.positionsMm.middleCols(3 * columnOf(take, blends[b].sources[s]), 3);
    take.markerNames.push_back(blends[b].name);
  }
  take.positionsMm = std::move(wider);
}

// The pair's markers in a fixed side order (lower x first, in the first frame where both are
// valid), so that every new pair blends left markers into its left one.
std::pair<int, int> sideOrdered(const Take& take, const Layout& layout, const MarkerGroup& g) {
  const int a = columnOf(take, layout.markers[g.markers[0]].name);
  const int b = columnOf(take, layout.markers[g.markers[1]].name);
  for (int f = 0; f < take.frameCount(); ++f)
    if (take.valid(f, a) && take.valid(f, b))
      return take.positionsMm(f, 3 * a) <= take.positionsMm(f, 3 * b)
                 ? std::pair{g.markers[0], g.markers[1]}
                 : std::pair{g.markers[1], g.markers[0]};
  return {g.markers[0], g.markers[1]};
}

}  // namespace

int setFaceMarkerCount(Actor& actor, int faceMarkers, std::uint64_t seed) {
  Layout& layout = actor.layout;
  const std::vector<MarkerGroup> groups = layout.faceGroups();
  int count = static_cast<int>(layout.faceMarkers().size());
  if (faceMarkers < count) {
    std::vector<char> drop(layout.markers.size(), 0);
    for (auto g = groups.rbegin(); g != groups.rend() && count > faceMarkers; ++g)
      for (int m : g->markers) drop[m] = 1, --count;
    std::vector<LayoutMarker> kept;
    for (std::size_t m = 0; m < layout.markers.size(); ++m)
      if (!drop[m]) kept.push_back(layout.markers[m]);
    layout.markers = std::move(kept);  // the takes' extra columns are ignored by name
    return count;
  }
  std::vector<std::pair<int, int>> pairs;
  const Take& first = actor.takes.front();
  for (const MarkerGroup& g : groups)
    if (g.markers.size() == 2) pairs.push_back(sideOrdered(first, layout, g));
  if (pairs.size() < 3 && faceMarkers > count)
    throw InputError("actor '" + actor.name + "' has fewer than 3 marker pairs to blend");
  Random random(seed);
  std::vector<Blend> blends;
  for (int j = 0; count + 2 <= faceMarkers; ++j, count += 2) {
    std::vector<int> chosen = drawDistinct(static_cast<int>(pairs.size()), 3, random);
    std::vector<double> w(3);
    double sum = 0.0;
    for (double& x : w) sum += (x = 0.2 + random.uniform());
    for (double& x : w) x /= sum;
    Blend left{"scale" + std::to_string(j) + "_L", {}, w},
        right{"scale" + std::to_string(j) + "_R", {}, w};
    for (int c : chosen) {
      left.sources.push_back(layout.markers[pairs[c].first].name);
      right.sources.push_back(layout.markers[pairs[c].second].name);
    }
    LayoutMarker l{left.name, MarkerRole::Face, right.name, std::nullopt};
    LayoutMarker r{right.name, MarkerRole::Face, left.name, std::nullopt};
    layout.markers.push_back(l);
    layout.markers.push_back(r);
    blends.push_back(std::move(left));
    blends.push_back(std::move(right));
  }
  for (Take& take : actor.takes) addBlends(take, blends);
  if (actor.basisTake) addBlends(*actor.basisTake, blends);
  return count;
}

std::vector<ScaleCell> parseScaleCells(const std::string& text) {
  std::vector<ScaleCell> cells;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    ScaleCell cell;
    char colon1 = 0, colon2 = 0;
    std::stringstream in(item);
    if (!(in >> cell.faceMarkers >> colon1 >> cell.frames >> colon2 >> cell.restarts) ||
        colon1 != ':' || colon2 != ':' || !in.eof() || cell.faceMarkers < 0 || cell.frames < 0 ||
        cell.restarts < 1)
      usageError("--scale-cells: '" + item +
                 "' is not FACE_MARKERS:FRAMES:RESTARTS (0 keeps the study's own)");
    cells.push_back(cell);
  }
  if (cells.empty()) usageError("--scale-cells needs at least one FACE_MARKERS:FRAMES:RESTARTS");
  return cells;
}

std::vector<ScaleCell> defaultScaleCells() {
  return {{66, 10000, 1000},   {150, 10000, 1000}, {500, 10000, 1000}, {66, 100000, 1000},
          {66, 1000000, 1000}, {66, 10000, 100},   {66, 10000, 10000}};
}

namespace {

struct CellResult {
  int faceMarkers = 0, frames = 0, kValues = 0, q = 0, sets = 0;
  double build = 0, preparation = 0, pfa = 0, evaluation = 0;
};

// In the child: builds the cell's actor, analyses it and writes the figures to `out`.
void runCell(const std::function<Study()>& load, AnalysisParameters parameters,
             const ScaleCell& cell, int out) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  Study study = load();
  if (study.actors.empty()) throw InputError("the study has no actor");
  Actor actor = std::move(study.actors.front());
  study.actors.clear();
  CellResult r;
  r.faceMarkers = cell.faceMarkers > 0 ? setFaceMarkerCount(actor, cell.faceMarkers, 15)
                                       : static_cast<int>(actor.layout.faceMarkers().size());
  for (std::size_t t = 0; t < actor.takes.size(); ++t) {
    if (cell.frames > 0) {
      extendTake(actor.takes[t], cell.frames);
      if (t < actor.truth.size()) actor.truth[t].reset();  // its frames no longer match
    }
    r.frames += actor.takes[t].frameCount();
  }
  parameters.pfa.restarts = cell.restarts;
  r.build = std::chrono::duration<double>(Clock::now() - started).count();
  // Handed over: the raw take goes once it is stabilised (1.6 GiB at 1M frames).
  const ActorAnalysis a = analyzeActor(std::move(actor), parameters, nullptr);
  r.preparation = a.timings.preparation;
  r.pfa = a.timings.pfa;
  r.evaluation = a.timings.evaluation;
  r.kValues = static_cast<int>(a.sweep.size());
  r.q = a.q;
  if (const auto* pfa = a.selection("pfa")) r.sets = static_cast<int>(pfa->size());
  const ssize_t written = write(out, &r, sizeof r);
  (void)written;
}

}  // namespace

int scaleBench(const std::function<Study()>& load, const std::string& what,
               AnalysisParameters parameters, const std::vector<ScaleCell>& cells) {
  parameters.greedy = false;
  parameters.randomDraws = 0;
  parameters.folds = 1;
  parameters.consensus = false;
  parameters.compare.clear();
  // The sweep's k values and the sets to evaluate grow with the face markers (to 500 and more
  // at 500 markers) and each set's evaluation with the frames: the table times k up to 20
  // unless --k-max says otherwise, and gives the cost per k and per set besides.
  if (parameters.pfa.kMax == 0) parameters.pfa.kMax = 20;
  std::cout << "machine: " << describeMachine(parameters.pfa.threads) << "\n";
  std::cout << "bench --scale: the first actor of " << what
            << ", PFA and the evaluation of its sets, threads "
            << resolveThreadCount(parameters.pfa.threads) << ", simd " << toString(simdPath())
            << ", k " << parameters.pfa.kMin << ".." << parameters.pfa.kMax
            << "; each cell in its own process, peak = its ru_maxrss\n";
  std::cout << "face markers    frames  restarts   build s  prepare s     PFA s  k values  PFA s/k"
               "   q  evaluate s  sets  eval s/set   total s  peak MiB\n"
            << std::flush;
  for (const ScaleCell& cell : cells) {
    int channel[2];
    if (pipe(channel) != 0) throw Error("bench --scale: no pipe");
    const pid_t child = fork();
    if (child < 0) throw Error("bench --scale: fork failed");
    if (child == 0) {
      close(channel[0]);
      int status = 0;
      try {
        runCell(load, parameters, cell, channel[1]);
      } catch (const std::exception& e) {
        std::cerr << "bench --scale: cell " << cell.faceMarkers << ":" << cell.frames << ":"
                  << cell.restarts << ": " << e.what() << "\n";
        status = 1;
      }
      close(channel[1]);
      _exit(status);
    }
    close(channel[1]);
    CellResult r;
    const ssize_t got = read(channel[0], &r, sizeof r);
    close(channel[0]);
    int status = 0;
    rusage usage{};
    wait4(child, &status, 0, &usage);
    if (got != static_cast<ssize_t>(sizeof r) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::cout << "cell " << cell.faceMarkers << ":" << cell.frames << ":" << cell.restarts
                << " failed\n";
      continue;
    }
    const double total = r.build + r.preparation + r.pfa + r.evaluation;
    std::cout << std::fixed << std::setprecision(2) << std::setw(12) << r.faceMarkers
              << std::setw(10) << r.frames << std::setw(10) << cell.restarts << std::setw(10)
              << r.build << std::setw(11) << r.preparation << std::setw(10) << r.pfa
              << std::setw(10) << r.kValues << std::setw(9) << std::setprecision(3)
              << (r.kValues > 0 ? r.pfa / r.kValues : 0.0) << std::setprecision(2) << std::setw(4)
              << r.q << std::setw(12) << r.evaluation << std::setw(6) << r.sets << std::setw(12)
              << std::setprecision(3) << (r.sets > 0 ? r.evaluation / r.sets : 0.0)
              << std::setprecision(2) << std::setw(10) << total << std::setprecision(0)
              << std::setw(10) << static_cast<double>(usage.ru_maxrss) / 1024.0 << "\n"
              << std::flush;
  }
  return 0;
}

}  // namespace markerlab::cli
