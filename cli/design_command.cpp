#include "design_command.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>

#include "arguments.h"
#include "figures_process.h"
#include "core/design/layout_design.h"
#include "core/util/error.h"
#include "core/util/parallel.h"
#include "io/design_io.h"
#include "io/file_error.h"
#include "io/layout_io.h"
#include "io/study_io.h"

namespace markerlab::cli {

namespace fs = std::filesystem;

namespace {

// What design and its bench share: the study, the actor, the options and the files they name.
struct DesignRequest {
  fs::path study;
  std::string actor;
  DesignOptions options;
  std::optional<std::string> weights, heldOut, keep, candidates;
};

DesignRequest parseDesignRequest(std::vector<std::string>& args, const std::string& command) {
  DesignRequest r;
  const auto actor = takeSingleOption(args, "--actor");
  const auto markers = takeSingleOption(args, "--markers");
  r.weights = takeSingleOption(args, "--weights");
  r.heldOut = takeSingleOption(args, "--held-out-weights");
  r.keep = takeSingleOption(args, "--keep");
  r.candidates = takeSingleOption(args, "--candidates-from");
  DesignOptions& o = r.options;
  if (auto v = takeSingleOption(args, "--min-spacing"))
    o.candidates.minSpacingMm = parseNumber("--min-spacing", *v, 0.0, 1000.0);
  if (auto v = takeSingleOption(args, "--min-motion"))
    o.candidates.minMotionMm = parseNumber("--min-motion", *v, 0.0, 1000.0);
  if (auto v = takeSingleOption(args, "--noise")) o.noiseMm = parseNumber("--noise", *v, 0.0, 1000.0);
  if (auto v = takeSingleOption(args, "--seed"))
    o.seed = static_cast<std::uint64_t>(parseInteger("--seed", *v, 0, 1LL << 62));
  if (auto v = takeSingleOption(args, "--threads"))
    o.threads = static_cast<int>(parseInteger("--threads", *v, 0, 1024));
  if (auto v = takeSingleOption(args, "--solver")) o.solver = parseSolverMode(*v);
  if (auto v = takeSingleOption(args, "--screen-frames"))
    o.screenFrames = static_cast<int>(parseInteger("--screen-frames", *v, 1, 100000000));
  if (auto v = takeSingleOption(args, "--head-markers"))
    o.candidates.headMarkers = static_cast<int>(parseInteger("--head-markers", *v, 4, 100));
  if (auto v = takeSingleOption(args, "--selector")) {
    if (*v == "best")
      o.selector = DesignSelector::BestHeldOut;
    else if (*v == "greedy")
      o.selector = DesignSelector::Greedy;
    else if (*v == "pfa")
      o.selector = DesignSelector::Pfa;
    else
      usageError("--selector must be best, greedy or pfa, not '" + *v + "'");
  }
  if (auto v = takeSingleOption(args, "--pfa-restarts"))
    o.pfaRestarts = static_cast<int>(parseInteger("--pfa-restarts", *v, 1, 1000000));
  r.study = onlyArgument(args, command, "STUDY.json");
  if (!actor) usageError(command + " needs --actor NAME");
  if (!markers) usageError(command + " needs --markers N");
  r.actor = *actor;
  o.maxFaceMarkers = static_cast<int>(parseInteger("--markers", *markers, 1, 100000));
  return r;
}

// The files read and the actor found; the study and the layouts it points into stay alive.
struct LoadedDesign {
  Study study;
  const Actor* actor = nullptr;
  DesignInput input;
  std::optional<Layout> keep, candidates;
  std::string weightsSource = "built-in mix", heldOutSource = "built-in mix";
};

void load(const DesignRequest& r, LoadedDesign& l) {
  l.study = readStudy(r.study, nullptr, r.options.threads);
  std::string names;
  for (const Actor& a : l.study.actors) {
    names += (names.empty() ? "" : ", ") + a.name;
    if (a.name == r.actor) l.actor = &a;
  }
  if (!l.actor)
    throw FileError(r.study, "actors", "no actor '" + r.actor + "' (the study has " + names + ")");
  if (!l.actor->scans || l.actor->scans->shapes.empty())
    throw FileError(r.study, "actor '" + l.actor->name + "'",
                    "has no scans: a layout is designed on the neutral scan and its shapes");
  const Scans& scans = *l.actor->scans;
  l.input.scans = &scans;
  l.input.actorLayout = &l.actor->layout;
  if (r.weights) {
    l.input.weights = readWeightsForShapes(*r.weights, scans.shapeNames);
    l.weightsSource = *r.weights;
  }
  if (r.heldOut) {
    l.input.heldOutWeights = readWeightsForShapes(*r.heldOut, scans.shapeNames);
    l.heldOutSource = *r.heldOut;
  } else if (!r.weights) {
    l.heldOutSource = "built-in mix, another draw";
  }
  if (r.keep) l.input.keep = &l.keep.emplace(readLayout(*r.keep));
  if (r.candidates) l.input.candidatesFrom = &l.candidates.emplace(readLayout(*r.candidates));
}

LayoutDesign runDesign(const DesignRequest& r, const LoadedDesign& l, const Progress* progress) {
  try {
    return designLayout(l.input, r.options, progress);
  } catch (const FileError&) {
    throw;
  } catch (const InputError& e) {
    // A fault of a kept or candidate layout names its file.
    const std::string what = e.what();
    if (r.keep && what.starts_with("--keep")) throw FileError(*r.keep, "", what);
    if (r.candidates && what.starts_with("candidates")) throw FileError(*r.candidates, "", what);
    throw;
  }
}

}  // namespace

int designCommand(std::vector<std::string> args) {
  const auto out = takeSingleOption(args, "-o", "--out");
  const bool force = takeFlag(args, "--force");
  const bool quiet = takeFlag(args, "--quiet");
  const bool figures = takeFlag(args, "--figures");
  const DesignRequest request = parseDesignRequest(args, "design");
  if (!out) usageError("design needs -o OUT.layout.json");
  if (figures) requireFigures();
  const DesignOutputPaths paths = designOutputPaths(*out);
  // Refuse before the work, not after it.
  for (const fs::path& p : {paths.layout, paths.tableCsv, paths.tableMarkdown, paths.report})
    refuseToOverwrite(p, force);
  if (figures && !force) refuseExistingDesignFigures(paths.picture);

  if (!quiet) std::cerr << "loading " << request.study.string() << "\n";
  LoadedDesign loaded;
  load(request, loaded);
  const Progress progress([&](const ProgressStep& s) {
    if (!quiet) std::cerr << std::lround(100 * s.fraction) << "% " << s.stage << "\n";
  });
  const LayoutDesign design = runDesign(request, loaded, &progress);

  const DesignOptions& options = request.options;
  DesignReportContext context;
  context.tool = std::string("markerlab ") + MARKERLAB_VERSION;
  context.study = request.study.string();
  context.actor = loaded.actor->name;
  context.weightsSource = loaded.weightsSource;
  context.heldOutSource = loaded.heldOutSource;
  context.maxFaceMarkers = options.maxFaceMarkers;
  context.noiseMm = options.noiseMm;
  context.minSpacingMm = options.candidates.minSpacingMm;
  context.minMotionMm = options.candidates.minMotionMm;
  context.seed = options.seed;
  context.shapeNames = loaded.actor->scans->shapeNames;
  writeDesign(paths, design, context, force);

  int face = 0, head = 0;
  for (const DesignedMarker& m : design.markers) (m.role == MarkerRole::Face ? face : head)++;
  std::cout << "actor " << context.actor << ": " << face << " face + " << head
            << " head markers from " << design.candidateSites << " candidate sites ("
            << design.candidateUnits << " pairs and midline sites)\n"
            << "  expected weight RMSE " << std::setprecision(3) << std::sqrt(design.mse)
            << " on " << context.weightsSource << " (" << design.framesChosenOn
            << " frames, the choice's own), " << std::sqrt(design.mseHeldout) << " on "
            << context.heldOutSource << " (" << design.framesHeldOut
            << " frames the choice did not see), noise " << options.noiseMm << " mm\n";
  for (const SelectorDesign& s : design.selectors)
    std::cout << "  " << (s.selector == design.selector ? "* " : "  ") << std::setw(6)
              << std::left << s.selector << std::right << " " << s.set.vertices.size()
              << " face markers, weight RMSE " << std::sqrt(s.set.mse) << " in sample, "
              << std::sqrt(s.set.mseHeldout) << " held out"
              << (s.selector == "pfa" ? " (k = " + std::to_string(s.k) + ")" : "") << "\n";
  std::cout << "  the layout is " << design.selector << "'s"
            << (design.selectorAsked ? " (--selector)" : ": the lower held-out error") << "\n";
  if (design.randomDraws > 0)
    std::cout << "  random paired layouts of the same size: median weight RMSE "
              << std::sqrt(design.randomMedianMse) << ", 10th percentile "
              << std::sqrt(design.randomP10Mse) << "; " << design.randomPercentile << " % of "
              << design.randomDraws << " do better\n";
  std::cout << "wrote " << paths.layout.string() << ", " << paths.tableMarkdown.string() << ", "
            << paths.tableCsv.string() << " and " << paths.report.string() << "\n";
  if (figures) return drawDesignFigures(paths.layout, request.study, context.actor, quiet);
  return 0;
}

int designBenchCommand(std::vector<std::string> args) {
  const DesignRequest request = parseDesignRequest(args, "bench --design");
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  LoadedDesign loaded;
  load(request, loaded);
  const double loading = std::chrono::duration<double>(Clock::now() - started).count();
  const auto designStarted = Clock::now();
  const LayoutDesign d = runDesign(request, loaded, nullptr);
  const double total = std::chrono::duration<double>(Clock::now() - designStarted).count();
  std::cout << "bench --design: actor " << loaded.actor->name << ", " << request.options.maxFaceMarkers
            << " markers from " << d.candidateSites << " candidate sites (" << d.candidateUnits
            << " units, " << d.unitsAfterThinning << " after thinning), " << d.framesChosenOn
            << " frames, threads " << resolveThreadCount(request.options.threads)
            << "; loading took " << std::fixed << std::setprecision(3) << loading << " s\n"
            << "design s   candidates s   choice s   held out s   PFA s\n"
            << std::setw(8) << total << std::setw(15) << d.timings.candidates << std::setw(11)
            << d.timings.choice << std::setw(13) << d.timings.heldOut << std::setw(8)
            << d.timings.pfa << "\n";
  for (const SelectorDesign& s : d.selectors)
    if (s.selector == "pfa")
      std::cout << "PFA: k = " << s.k << ", " << s.q << " principal components, "
                << request.options.pfaRestarts << " restarts per k\n";
  return 0;
}

}  // namespace markerlab::cli
