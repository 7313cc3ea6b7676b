#include "commands.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>

#include "arguments.h"
#include "figures_process.h"
#include "scale_bench.h"
#include "core/study/analysis.h"
#include "demo/demo_study.h"
#include "core/util/error.h"
#include "core/capture/marker_data.h"
#include "core/util/parallel.h"
#include "core/util/simd.h"
#include "io/c3d_reader.h"
#include "core/study/consensus.h"
#include "core/study/layout_score.h"
#include "io/evaluation_io.h"
#include "io/file_error.h"
#include "io/file_kind.h"
#include "io/json_util.h"
#include "io/layout_io.h"
#include "io/machine_info.h"
#include "io/results_io.h"
#include "io/scan_io.h"
#include "io/sha256.h"
#include "io/study_io.h"
#include "io/take_io.h"

namespace markerlab::cli {

namespace fs = std::filesystem;

namespace {

const std::string kTool = std::string("markerlab ") + MARKERLAB_VERSION;

AnalysisParameters parseParameters(std::vector<std::string>& args) {
  AnalysisParameters p = AnalysisParameters::toolDefaults();
  if (auto v = takeOption(args, "--restarts"))
    p.pfa.restarts = static_cast<int>(parseInteger("--restarts", *v, 1, 1000000));
  if (auto v = takeOption(args, "--seed"))
    p.pfa.seed = static_cast<std::uint64_t>(parseInteger("--seed", *v, 0, 1LL << 62));
  if (auto v = takeOption(args, "--threads"))
    p.pfa.threads = static_cast<int>(parseInteger("--threads", *v, 0, 1024));
  if (auto v = takeOption(args, "--variance"))
    p.variance = parseNumber("--variance", *v, 1e-6, 1.0);
  if (auto v = takeOption(args, "--k-min"))
    p.pfa.kMin = static_cast<int>(parseInteger("--k-min", *v, 1, 100000));
  if (auto v = takeOption(args, "--k-max"))
    p.pfa.kMax = static_cast<int>(parseInteger("--k-max", *v, 1, 100000));
  if (auto v = takeOption(args, "--solver")) p.solver = parseSolverMode(*v);
  if (auto v = takeOption(args, "--max-gap"))
    p.maxGapFrames = static_cast<int>(parseInteger("--max-gap", *v, 0, 1000000));
  if (auto v = takeOption(args, "--basis-window")) {
    if (*v != "hold") {
      p.basisWindow.fixed = true;
      p.basisWindow.fixedHalfWidth =
          static_cast<int>(parseInteger("--basis-window", *v, 0, 100000));
    }
  }
  if (auto v = takeOption(args, "--hold-tolerance"))
    p.basisWindow.holdToleranceMm = parseNumber("--hold-tolerance", *v, 0.0, 1000.0);
  if (auto v = takeOption(args, "--best-rule")) p.bestRule.kind = parseBestSetRule(*v);
  if (auto v = takeOption(args, "--best-threshold"))
    p.bestRule.threshold = parseNumber("--best-threshold", *v, 0.0, 1e30);
  if (auto v = takeOption(args, "--knee-weight"))
    p.bestRule.errorWeight = parseNumber("--knee-weight", *v, 1e-6, 1e6);
  if (auto v = takeOption(args, "--best-rmse"))
    p.bestRule.rmse = parseNumber("--best-rmse", *v, 0.0, 1e30);
  if (takeFlag(args, "--absolute-rows")) p.pfa.absoluteRows = true;
  if (takeFlag(args, "--sweep-to-k-max")) p.pfa.stopWhenComplete = false;
  if (auto v = takeOption(args, "--selectors")) {
    // PFA always runs: it is the reproduction, and `sweep` is its curve.
    p.greedy = false;
    bool random = false;
    std::stringstream list(*v);
    for (std::string name; std::getline(list, name, ',');) {
      if (name == "pfa") continue;
      if (name == "greedy")
        p.greedy = true;
      else if (name == "random")
        random = true;
      else if (name == "consensus")
        p.consensus = true;
      else
        usageError("--selectors: unknown selector '" + name +
                   "' (expected pfa, greedy, random, consensus)");
    }
    if (!random) p.randomDraws = 0;
  }
  if (takeFlag(args, "--consensus")) p.consensus = true;
  if (auto v = takeOption(args, "--random-draws"))
    p.randomDraws = static_cast<int>(parseInteger("--random-draws", *v, 0, 100000));
  if (auto v = takeOption(args, "--folds"))
    p.folds = static_cast<int>(parseInteger("--folds", *v, 1, 100));
  if (auto v = takeOption(args, "--random-frames"))
    p.randomFrames = static_cast<int>(parseInteger("--random-frames", *v, 1, 100000000));
  if (auto v = takeOption(args, "--screen-frames"))
    p.screenFrames = static_cast<int>(parseInteger("--screen-frames", *v, 1, 100000000));
  if (p.pfa.kMax > 0 && p.pfa.kMax < p.pfa.kMin)
    usageError("--k-max " + std::to_string(p.pfa.kMax) + " is below --k-min " +
               std::to_string(p.pfa.kMin));
  return p;
}

// A progress bar on a terminal; on a pipe or a log file, one line per stage so the log stays
// readable.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), terminal_(isatty(STDERR_FILENO) != 0) {}
  ~ProgressPrinter() { finish(); }
  void operator()(const ProgressStep& step) {
    if (quiet_) return;
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (terminal_) {
      if (now - last_ < std::chrono::milliseconds(100) && step.fraction < 1.0) return;
      last_ = now;
      const int width = 30;
      const int filled = static_cast<int>(std::lround(std::clamp(step.fraction, 0.0, 1.0) * width));
      std::string stage = step.stage.substr(0, 45);
      std::fprintf(stderr, "\r[%s%s] %3d%% %-45s", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(),
                   static_cast<int>(std::lround(step.fraction * 100)), stage.c_str());
      std::fflush(stderr);
      dirty_ = true;
      return;
    }
    // Lines: a new stage word (not every k), or every 10 %.
    const std::string kind = step.stage.substr(0, step.stage.find(" k="));
    const int decile = static_cast<int>(step.fraction * 10);
    if (kind == lastKind_ && decile == lastDecile_) return;
    lastKind_ = kind;
    lastDecile_ = decile;
    std::fprintf(stderr, "%3d%% %s\n", static_cast<int>(std::lround(step.fraction * 100)),
                 step.stage.c_str());
  }
  void finish() {
    if (dirty_) std::fprintf(stderr, "\n");
    dirty_ = false;
  }

 private:
  bool quiet_, terminal_;
  bool dirty_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
  std::string lastKind_;
  int lastDecile_ = -1;
};

// The best set as the summary and `info` print it: which rule, which selector, its errors.
std::string bestSetText(const ActorAnalysis& a) {
  const bool weights = a.metric == ErrorMetric::WeightMse;
  std::ostringstream out;
  if (a.recommended) {
    const Recommendation& r = *a.recommended;
    out << "best set (" << r.rule;
    if (r.rule == "rmse") out << " <= " << std::setprecision(3) << r.threshold;
    out << ", from " << r.selector << "): " << r.set.faceMarkers.size() << " face markers";
    if (r.set.k > 0) out << " (k = " << r.set.k << ")";
    out << ", " << (weights ? "weight MSE " : "reconstruction error ") << std::setprecision(4)
        << r.set.error << (weights ? "" : " mm");
    if (r.set.errorHeldout) out << ", held out " << std::setprecision(4) << *r.set.errorHeldout;
    if (!r.thresholdMet) out << " (no set meets the threshold: the lowest error)";
  } else if (a.best >= 0) {
    const SweepPoint& b = a.sweep[a.best];
    out << "best set (" << a.bestRule << ") k = " << b.k << ", " << b.faceMarkers.size()
        << " face markers, " << (weights ? "weight MSE " : "reconstruction error ")
        << std::setprecision(4) << b.error << (weights ? "" : " mm");
  }
  return out.str();
}

// The three shapes the best set recovers worst: what a user would see go wrong.
std::string worstShapesText(const ActorAnalysis& a) {
  if (!a.recommended || a.recommended->set.shapeRmse.empty() || !a.basis) return "";
  const std::vector<double>& rmse = a.recommended->set.shapeRmse;
  std::vector<int> order(rmse.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return rmse[x] > rmse[y]; });
  std::ostringstream out;
  out << "worst shapes:";
  for (std::size_t i = 0; i < std::min<std::size_t>(3, order.size()); ++i)
    out << (i ? ", " : " ") << a.basis->shapeNames[order[i]] << " RMSE " << std::setprecision(3)
        << rmse[order[i]];
  return out.str();
}

// A layout file's face markers by name, for `analyze --compare` and `evaluate`.
LayoutToCompare layoutToCompare(const std::string& file) {
  LayoutToCompare layout;
  layout.source = file;
  for (const LayoutMarker& m : readLayout(file).markers)
    if (m.role == MarkerRole::Face) layout.faceMarkers.push_back(m.name);
  return layout;
}

// One layout for every actor: per count every actor's error with the common set beside the
// actor's own greedy set of that count, and the count the rule picks for the whole study.
void printConsensus(const StudyAnalysis& analysis) {
  if (analysis.actors.empty() || !analysis.actors.front().selection("consensus")) return;
  const std::vector<SelectedSet>& sets = *analysis.actors.front().selection("consensus");
  bool met = true;
  const std::optional<int> best = consensusBest(analysis, analysis.parameters, &met);
  std::cout << "one layout for every actor (consensus; weight MSE, in brackets the actor's own "
               "greedy set):\n  markers";
  for (const ActorAnalysis& a : analysis.actors) std::cout << std::setw(24) << a.name;
  std::cout << "\n";
  for (std::size_t c = sets.size(); c-- > 0;) {
    const std::size_t count = sets[c].faceMarkers.size();
    // The table reads from the complete set down; every fifth count and the chosen one.
    if (count % 5 != 0 && !(best && static_cast<std::size_t>(*best) == c)) continue;
    std::cout << "  " << std::setw(7) << count;
    for (const ActorAnalysis& a : analysis.actors) {
      const SelectedSet& mine = (*a.selection("consensus"))[c];
      std::ostringstream cell;
      cell << std::setprecision(3) << mine.error;
      if (const std::vector<SelectedSet>* own = a.selection("greedy")) {
        // The actor's own path may step over this count (pairs go two at a time).
        std::string mineText = "-";
        for (const SelectedSet& g : *own)
          if (g.faceMarkers.size() == count) {
            std::ostringstream e;
            e << std::setprecision(3) << g.error;
            mineText = e.str();
          }
        cell << " (" << mineText << ")";
      }
      std::cout << std::setw(24) << cell.str();
    }
    if (best && static_cast<std::size_t>(*best) == c) std::cout << "   <- best for every actor";
    std::cout << "\n";
  }
  if (best && !met) std::cout << "  no count meets the rule for every actor: the lowest error\n";
}

void printSummary(const StudyAnalysis& analysis) {
  for (const ActorAnalysis& a : analysis.actors) {
    std::cout << "actor " << a.name << ": " << a.faceMarkerNames.size() << " face + "
              << a.headMarkerNames.size() << " head markers, " << a.framesUsed
              << " complete frames, q = " << a.q << " (" << std::setprecision(4)
              << 100 * a.explainedVariance << " % variance), " << a.sweep.size() << " values of k";
    if (a.truthRmse) std::cout << ", truth RMSE " << std::setprecision(3) << *a.truthRmse;
    std::cout << "\n";
    std::cout << "  " << bestSetText(a) << "\n";
    if (const std::string worst = worstShapesText(a); !worst.empty())
      std::cout << "  " << worst << "\n";
  }
}

}  // namespace

int analyzeCommand(std::vector<std::string> args, bool demo) {
  const auto outOption = takeOption(args, "--out");
  const bool force = takeFlag(args, "--force");
  const bool quiet = takeFlag(args, "--quiet");
  const bool figures = takeFlag(args, "--figures");
  const std::vector<std::string> compare = takeRepeatedOption(args, "--compare");
  // Only these actors, in the study's order: one task of a cluster job each (docs/cluster.md).
  const std::vector<std::string> actors = takeRepeatedOption(args, "--actor");
  AnalysisParameters parameters = parseParameters(args);
  for (const std::string& file : compare) parameters.compare.push_back(layoutToCompare(file));
  if (!outOption) usageError("--out DIR is required");
  if (figures) requireFigures();
  const fs::path out = *outOption;
  fs::path studyPath;
  if (demo) {
    if (!args.empty()) usageError("unexpected argument '" + args.front() + "'");
    const fs::path studyFolder = out / "study";
    if (!force && fs::exists(studyFolder / "demo.study.json"))
      throw FileError(studyFolder / "demo.study.json", "",
                      "exists already; pass --force to overwrite");
    std::cerr << "writing the demo study to " << studyFolder.string() << "\n";
    studyPath = writeStudyFiles(makeDemoStudy(), studyFolder, "demo");
  } else {
    if (args.size() != 1)
      usageError(args.empty() ? "analyze needs a STUDY.json"
                              : "unexpected argument '" + args[1] + "'");
    studyPath = args[0];
  }
  // Refuse before an hour of work, not after it.
  if (!force && fs::exists(out / "results.json"))
    throw FileError(out / "results.json", "",
                    "exists already; choose another folder or pass --force");
  ProgressPrinter printer(quiet);
  Progress progress([&](const ProgressStep& s) { printer(s); });
  if (!quiet) std::cerr << "loading " << studyPath.string() << "\n";
  const int threads = parameters.pfa.threads;
  const std::vector<std::string> names = readStudyActorNames(studyPath, actors);
  std::optional<Study> study;
  std::optional<Actor> first;  // the first actor, read last and kept for its analysis
  if (parameters.consensus) {
    // The consensus's search reads every actor's frames at once.
    study = readStudy(studyPath, &progress, threads, actors);
  } else {
    // Every actor's files read and checked first, so that a fault in any of them stops the run
    // before the work rather than after it; but one actor at a time, and the others are read
    // again just before their analysis, so that a study of long takes holds one actor's frames
    // at a time, not every actor's. (One actor, as a cluster task runs, is read once.)
    const Progress checking(&progress, 0.0, 0.0, "checking: ");
    for (std::size_t a = 1; a < names.size(); ++a)
      readStudy(studyPath, &checking, threads, {names[a]});
    first = std::move(readStudy(studyPath, &progress, threads, {names.front()}).actors.front());
  }
  // The bytes just read, so that merge can tell parts of this study from parts of an edited one.
  const std::string studySha256 = fileSha256(studyPath);
  const std::string filesSha256 = studyFilesSha256(studyPath);
  if (figures && !force) refuseExistingFigures(names, out);
  // Handed over: nothing below reads the takes, which then go as soon as they are stabilised.
  const StudyAnalysis analysis =
      study ? analyzeStudy(std::move(*study), parameters, &progress)
            : analyzeActorsInTurn(
                  names.size(),
                  [&](std::size_t a, const Progress* loading) {
                    if (a == 0) return std::move(*first);  // loaded once, in this order
                    return std::move(
                        readStudy(studyPath, loading, threads, {names[a]}).actors.front());
                  },
                  parameters, &progress);
  printer.finish();
  writeResults(out, analysis, kTool, force, studyPath.string(), studySha256, filesSha256);
  printSummary(analysis);
  printConsensus(analysis);
  std::cout << "wrote " << (out / "results.json").string() << " and "
            << (out / "curve.csv").string() << "\n";
  if (!figures) return 0;
  if (!quiet) std::cerr << "rendering the figures\n";
  return drawFigures(out / "results.json", quiet);
}

namespace {

void printLayoutInfo(const fs::path& path) {
  const Layout layout = readLayout(path);
  const auto groups = layout.faceGroups();
  int pairs = 0;
  for (const auto& g : groups) pairs += g.markers.size() == 2;
  std::cout << path.string() << ": layout, " << layout.markers.size()
            << " markers: " << layout.headMarkers().size() << " head, "
            << layout.faceMarkers().size() << " face (" << pairs << " left/right pairs, "
            << groups.size() - pairs << " midline)\n";
  for (const auto& m : layout.markers)
    std::cout << "  " << std::left << std::setw(24) << m.name
              << (m.role == MarkerRole::Head ? "head" : "face")
              << (m.mirror.empty() ? "" : "  mirror " + m.mirror)
              << (m.vertex ? "  vertex " + std::to_string(*m.vertex) : "") << "\n";
}

void printStudyInfo(const fs::path& path) {
  const Study study = readStudy(path);
  std::cout << path.string() << ": study, " << study.actors.size() << " actors\n";
  for (const Actor& a : study.actors) {
    std::cout << "  actor " << a.name << ": " << a.layout.faceMarkers().size() << " face + "
              << a.layout.headMarkers().size() << " head markers";
    if (a.scans)
      std::cout << ", scans: neutral with " << a.scans->vertexCount() << " vertices and "
                << a.scans->shapes.size() << " shapes";
    else
      std::cout << ", plain capture (no scans: judged by reconstruction error)";
    std::cout << "\n";
    if (a.basisTake)
      std::cout << "    basis take " << a.basisTake->source << ": " << a.basisTake->frameCount()
                << " frames, neutral frame " << a.basis->neutralFrame << "\n";
    for (const Take& t : a.takes)
      std::cout << "    take " << t.source << ": " << t.frameCount() << " frames at "
                << t.rateHz << " Hz\n";
  }
}

void printResultsInfo(const fs::path& path) {
  const ResultsFile r = readResults(path);
  const AnalysisParameters& p = r.analysis.parameters;
  std::cout << path.string() << ": results of " << r.tool << ", " << r.analysis.actors.size()
            << " actors, " << p.pfa.restarts << " restarts, seed " << p.pfa.seed << ", solver "
            << toString(p.solver) << "\n";
  if (!r.study.empty()) std::cout << "  study " << r.study << "\n";
  for (const ActorAnalysis& a : r.analysis.actors) {
    std::cout << "  actor " << a.name << ": " << a.faceMarkerNames.size()
              << " face markers, q = " << a.q << ", " << a.sweep.size() << " values of k";
    if (const std::string best = bestSetText(a); !best.empty()) std::cout << "; " << best;
    std::cout << "\n";
  }
}

void printTakeInfo(const fs::path& path) {
  // Read as analyze reads it, so that the names below are the ones a layout must use.
  TakeReadInfo read;
  const Take take = readTakeWithInfo(path, read);
  std::cout << path.string() << ": take, " << take.markerCount() << " markers, "
            << take.frameCount() << " frames at " << take.rateHz << " Hz ("
            << std::setprecision(4) << (take.rateHz > 0 ? take.frameCount() / take.rateHz : 0.0)
            << " s)\n";
  if (const auto& c3d = read.c3d)
    std::cout << "  C3D: " << c3d->processor << ", " << (c3d->floatStorage ? "float" : "integer")
              << " storage, POINT:SCALE " << c3d->pointScale << ", units "
              << (c3d->units.empty() ? "(none: mm)" : c3d->units) << ", "
              << c3d->analogSamplesPerFrame << " analog samples per frame\n";
  for (const std::string& w : read.warnings) std::cout << "  warning: " << w << "\n";
  if (!read.subjectPrefix.empty())
    std::cout << "  subject prefix '" << read.subjectPrefix << "' stripped from "
              << std::count_if(
                     read.originalNames.begin(), read.originalNames.end(),
                     [&](const std::string& n) { return n.starts_with(read.subjectPrefix); })
              << " of " << read.originalNames.size() << " labels\n";
  if (read.nonFiniteSamples > 0)
    std::cout << "  " << read.nonFiniteSamples
              << " samples marked valid have non-finite coordinates: read as gaps\n";
  const auto gaps = gapReport(take.positionsMm);
  long invalid = 0;
  for (const auto& g : gaps) invalid += g.invalidFrames;
  std::cout << "  gaps: " << invalid << " invalid of "
            << static_cast<long>(take.frameCount()) * take.markerCount() << " samples\n";
  for (int m = 0; m < take.markerCount(); ++m) {
    std::cout << "  " << std::left << std::setw(24) << take.markerNames[m];
    if (gaps[m].invalidFrames == 0)
      std::cout << "no gaps\n";
    else
      std::cout << gaps[m].invalidFrames << " invalid frames in " << gaps[m].runs
                << " gaps, longest " << gaps[m].longestRun << "\n";
  }
}

void printScanInfo(const fs::path& path) {
  const ScanMesh mesh = readScan(path);
  const Eigen::Vector3d lo = mesh.vertices.colwise().minCoeff(),
                        hi = mesh.vertices.colwise().maxCoeff();
  std::cout << path.string() << ": scan, " << mesh.vertices.rows() << " vertices, "
            << mesh.triangles.rows() << " triangles, bounding box (" << lo.transpose() << ") .. ("
            << hi.transpose() << ") mm\n";
}

}  // namespace

// By content, as the readers choose (file_kind.h): a TRC take named .txt or a results file
// with any name is shown for what it is; scans (whose readers go by extension) and JSON
// without a MarkerLab format in its first bytes by extension.
int infoCommand(const std::vector<std::string>& args) {
  if (args.size() != 1) usageError("info needs exactly one FILE");
  const fs::path path = args[0];
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  switch (fileKindOf(path)) {
    case FileKind::Layout:
      printLayoutInfo(path);
      return 0;
    case FileKind::Study:
      printStudyInfo(path);
      return 0;
    case FileKind::Results:
      printResultsInfo(path);
      return 0;
    case FileKind::C3dTake:
    case FileKind::TrcTake:
    case FileKind::CsvTake:
      printTakeInfo(path);
      return 0;
    default:
      break;
  }
  if (ext == ".json") {
    const auto j = json_util::readJsonFile(path);
    const std::string format = j.is_object() && j.contains("format") && j["format"].is_string()
                                   ? j["format"].get<std::string>()
                                   : "";
    if (format == "markerlab-layout") {
      printLayoutInfo(path);
      return 0;
    }
    if (format == "markerlab-study") {
      printStudyInfo(path);
      return 0;
    }
    if (format == "markerlab-results") {
      printResultsInfo(path);
      return 0;
    }
    throw FileError(path, "format",
                    "expected \"markerlab-layout\", \"markerlab-study\" or \"markerlab-results\"");
  }
  if (ext == ".c3d" || ext == ".csv" || ext == ".trc") {
    printTakeInfo(path);
    return 0;
  }
  if (ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl") {
    printScanInfo(path);
    return 0;
  }
  throw FileError(path, "",
                  "unknown kind of file: " + describeFile(path) +
                      " (expected a C3D, TRC or CSV take, a .obj, .ply, .off or .stl scan, or a "
                      "MarkerLab layout, study or results file)");
}

namespace {

// The most memory the process has held so far (Linux reports ru_maxrss in KiB).
double peakResidentMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace

int evaluateCommand(std::vector<std::string> args) {
  const std::vector<std::string> layouts = takeRepeatedOption(args, "--layout");
  const auto outOption = takeOption(args, "--out");
  const bool force = takeFlag(args, "--force");
  const bool quiet = takeFlag(args, "--quiet");
  const AnalysisParameters parameters = parseParameters(args);
  if (args.size() != 1)
    usageError(args.empty() ? "evaluate needs a STUDY.json" : "unexpected argument '" + args[1] + "'");
  if (layouts.empty()) usageError("evaluate needs at least one --layout L.layout.json");
  const fs::path studyPath = args[0];
  if (outOption && !force && fs::exists(fs::path(*outOption) / "evaluation.json"))
    throw FileError(fs::path(*outOption) / "evaluation.json", "",
                    "exists already; choose another folder or pass --force");
  std::vector<LayoutToCompare> read;
  for (const std::string& l : layouts) read.push_back(layoutToCompare(l));
  ProgressPrinter printer(quiet);
  Progress progress([&](const ProgressStep& s) { printer(s); });
  const Study study = readStudy(studyPath, &progress, parameters.pfa.threads);
  std::vector<ActorAnalysis> prepared;
  prepared.reserve(study.actors.size());
  std::vector<ActorEvaluation> out;
  for (const Actor& actor : study.actors) {
    prepared.push_back(prepareActor(actor, parameters, &progress));
    const ActorAnalysis& a = prepared.back();
    ActorEvaluation e;
    e.actor = &a;
    // The layout's head markers are not needed: the actor's own stabilise every frame.
    for (const LayoutToCompare& layout : read) {
      const std::vector<int> set = layoutFaceMarkers(a, layout);
      e.compared.push_back({layout.source, scoreLayout(actor, a, set, parameters, &progress)});
    }
    out.push_back(std::move(e));
  }
  printer.finish();
  std::cout << "actor       layout                              markers  weight MSE  held out"
               "   random %\n";
  for (const ActorEvaluation& e : out)
    for (const ScoredLayout& s : e.compared)
      std::cout << std::left << std::setw(12) << e.actor->name << std::setw(36)
                << fs::path(s.layout).filename().string() << std::right << std::setw(7)
                << s.score.set.faceMarkers.size() << std::setw(12) << std::setprecision(4)
                << s.score.set.error << std::setw(10)
                << (s.score.set.errorHeldout ? *s.score.set.errorHeldout : NAN) << std::setw(11)
                << std::setprecision(3) << s.score.randomPercentile << "\n";
  if (outOption) {
    writeEvaluation(*outOption, out, kTool, studyPath.string(), force);
    std::cout << "wrote " << (fs::path(*outOption) / "evaluation.json").string() << "\n";
  }
  return 0;
}

int benchCommand(std::vector<std::string> args) {
  const bool quiet = !takeFlag(args, "--progress");
  std::optional<int> frames;
  if (auto v = takeOption(args, "--frames"))
    frames = static_cast<int>(parseInteger("--frames", *v, 1, 100000000));
  const bool scale = takeFlag(args, "--scale");
  const auto scaleCells = takeOption(args, "--scale-cells");
  AnalysisParameters parameters = parseParameters(args);
  if (args.size() > 1) usageError("unexpected argument '" + args[1] + "'");
  if (scale || scaleCells) {
    if (frames) usageError("bench --scale sets the frames per cell (--scale-cells), not --frames");
    const std::optional<std::string> path =
        args.empty() ? std::nullopt : std::optional<std::string>(args[0]);
    return scaleBench(
        [&] { return path ? readStudy(*path, nullptr, parameters.pfa.threads) : makeDemoStudy(); },
        path ? *path : std::string("the built-in demo study"), parameters,
        scaleCells ? parseScaleCells(*scaleCells) : defaultScaleCells());
  }
  using Clock = std::chrono::steady_clock;
  const auto loadStarted = Clock::now();
  Study study =
      args.empty() ? makeDemoStudy() : readStudy(args[0], nullptr, parameters.pfa.threads);
  const double loadSeconds = std::chrono::duration<double>(Clock::now() - loadStarted).count();
  long long performanceFrames = 0;
  for (Actor& actor : study.actors) {
    for (std::size_t t = 0; t < actor.takes.size(); ++t) {
      if (frames) {
        extendTake(actor.takes[t], *frames);
        if (t < actor.truth.size()) actor.truth[t].reset();  // its frames no longer match
      }
      performanceFrames += actor.takes[t].frameCount();
    }
  }
  ProgressPrinter printer(quiet);
  Progress progress([&](const ProgressStep& s) { printer(s); });
  const double loadedMiB = peakResidentMiB();
  // The machine with the table: figures from two machines or SIMD paths are not comparable.
  std::cout << "machine: " << describeMachine(parameters.pfa.threads) << "\n";
  std::cout << "bench: " << (args.empty() ? std::string("built-in demo study") : args[0]) << ", "
            << parameters.pfa.restarts << " restarts, threads "
            << resolveThreadCount(parameters.pfa.threads) << ", simd " << toString(simdPath())
            << ", " << performanceFrames << " performance frames"
            << (frames ? " (each take extended to " + std::to_string(*frames) + ")" : "")
            << "; loading took " << std::fixed << std::setprecision(3) << loadSeconds << " s\n";
  std::cout << "actor        total s   prepare s   PFA s   evaluate s   greedy s   random s"
               "    folds s   k values   k-means runs/s\n";
  double total = 0;
  long long runs = 0;
  double pfaTotal = 0;
  for (Actor& actor : study.actors) {
    const auto started = Clock::now();
    // Handed over, as analyze hands its study: the peak below is the analysis's own.
    const ActorAnalysis a = analyzeActor(std::move(actor), parameters, &progress);
    const double s = std::chrono::duration<double>(Clock::now() - started).count();
    total += s;
    runs += a.timings.kMeansRuns;
    pfaTotal += a.timings.pfa;
    std::cout << std::left << std::setw(12) << a.name << std::right << std::setw(8) << s
              << std::setw(12) << a.timings.preparation << std::setw(8) << a.timings.pfa
              << std::setw(13) << a.timings.evaluation << std::setw(11) << a.timings.greedy
              << std::setw(11) << a.timings.random << std::setw(11) << a.timings.folds
              << std::setw(11) << a.sweep.size()
              << std::setw(17) << std::setprecision(0)
              << (a.timings.pfa > 0 ? a.timings.kMeansRuns / a.timings.pfa : 0.0)
              << std::setprecision(3) << "\n";
  }
  std::cout << std::left << std::setw(12) << "total" << std::right << std::setw(8) << total
            << std::setw(70) << "" << std::setw(17) << std::setprecision(0)
            << (pfaTotal > 0 ? runs / pfaTotal : 0.0) << "\n";
  // markerlab-cli maps no Qt or VTK, so the process's peak is the study's and the analysis's.
  std::cout << "peak memory: " << std::setprecision(1) << loadedMiB
            << " MiB resident after loading the study, " << peakResidentMiB()
            << " MiB after the analysis (getrusage ru_maxrss)\n";
  return 0;
}

}  // namespace markerlab::cli
