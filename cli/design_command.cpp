#include "design_command.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "arguments.h"
#include "core/design/layout_design.h"
#include "core/util/error.h"
#include "io/design_io.h"
#include "io/file_error.h"
#include "io/layout_io.h"
#include "io/study_io.h"

namespace markerlab::cli {

namespace fs = std::filesystem;

int designCommand(std::vector<std::string> args) {
  const auto actorName = takeOption(args, "--actor");
  const auto markers = takeOption(args, "--markers");
  const auto out = takeOption(args, "-o", "--out");
  const auto weightsFile = takeOption(args, "--weights");
  const auto heldOutFile = takeOption(args, "--held-out-weights");
  const auto keepFile = takeOption(args, "--keep");
  const auto candidatesFile = takeOption(args, "--candidates-from");
  const bool force = takeFlag(args, "--force");
  const bool quiet = takeFlag(args, "--quiet");
  const bool figures = takeFlag(args, "--figures");
  DesignOptions options;
  if (auto v = takeOption(args, "--min-spacing"))
    options.candidates.minSpacingMm = parseNumber("--min-spacing", *v, 0.0, 1000.0);
  if (auto v = takeOption(args, "--min-motion"))
    options.candidates.minMotionMm = parseNumber("--min-motion", *v, 0.0, 1000.0);
  if (auto v = takeOption(args, "--noise"))
    options.noiseMm = parseNumber("--noise", *v, 0.0, 1000.0);
  if (auto v = takeOption(args, "--seed"))
    options.seed = static_cast<std::uint64_t>(parseInteger("--seed", *v, 0, 1LL << 62));
  if (auto v = takeOption(args, "--threads"))
    options.threads = static_cast<int>(parseInteger("--threads", *v, 0, 1024));
  if (auto v = takeOption(args, "--solver")) options.solver = parseSolverMode(*v);
  if (auto v = takeOption(args, "--screen-frames"))
    options.screenFrames = static_cast<int>(parseInteger("--screen-frames", *v, 1, 100000000));
  if (auto v = takeOption(args, "--head-markers"))
    options.candidates.headMarkers = static_cast<int>(parseInteger("--head-markers", *v, 4, 100));
  const fs::path studyPath = onlyArgument(args, "design", "STUDY.json");
  if (!actorName) usageError("design needs --actor NAME");
  if (!markers) usageError("design needs --markers N");
  if (!out) usageError("design needs -o OUT.layout.json");
  if (figures) usageError("--figures: the head picture of a design is not available yet");
  options.maxFaceMarkers = static_cast<int>(parseInteger("--markers", *markers, 1, 100000));
  const DesignOutputPaths paths = designOutputPaths(*out);
  // Refuse before the work, not after it.
  for (const fs::path& p : {paths.layout, paths.tableCsv, paths.tableMarkdown, paths.report})
    refuseToOverwrite(p, force);

  if (!quiet) std::cerr << "loading " << studyPath.string() << "\n";
  const Study study = readStudy(studyPath, nullptr, options.threads);
  const Actor* actor = nullptr;
  std::string names;
  for (const Actor& a : study.actors) {
    names += (names.empty() ? "" : ", ") + a.name;
    if (a.name == *actorName) actor = &a;
  }
  if (!actor)
    throw FileError(studyPath, "actors", "no actor '" + *actorName + "' (the study has " + names + ")");
  if (!actor->scans || actor->scans->shapes.empty())
    throw FileError(studyPath, "actor '" + actor->name + "'",
                    "has no scans: a layout is designed on the neutral scan and its shapes");
  const Scans& scans = *actor->scans;

  DesignInput input;
  input.scans = &scans;
  input.actorLayout = &actor->layout;
  DesignReportContext context;
  context.weightsSource = "built-in mix";
  context.heldOutSource = "built-in mix";
  if (weightsFile) {
    input.weights = readWeightsForShapes(*weightsFile, scans.shapeNames);
    context.weightsSource = *weightsFile;
  }
  if (heldOutFile) {
    input.heldOutWeights = readWeightsForShapes(*heldOutFile, scans.shapeNames);
    context.heldOutSource = *heldOutFile;
  } else if (!weightsFile) {
    context.heldOutSource = "built-in mix, another draw";
  }
  std::optional<Layout> keep, candidates;
  if (keepFile) input.keep = &keep.emplace(readLayout(*keepFile));
  if (candidatesFile) input.candidatesFrom = &candidates.emplace(readLayout(*candidatesFile));
  const Progress progress([&](const ProgressStep& s) {
    if (!quiet) std::cerr << std::lround(100 * s.fraction) << "% " << s.stage << "\n";
  });
  LayoutDesign design;
  try {
    design = designLayout(input, options, &progress);
  } catch (const FileError&) {
    throw;
  } catch (const InputError& e) {
    // Name the file a kept or candidate layout came from.
    const std::string what = e.what();
    if (keepFile && what.starts_with("--keep")) throw FileError(*keepFile, "", what);
    if (candidatesFile && what.starts_with("candidates")) throw FileError(*candidatesFile, "", what);
    throw;
  }

  context.tool = std::string("markerlab ") + MARKERLAB_VERSION;
  context.study = studyPath.string();
  context.actor = actor->name;
  context.maxFaceMarkers = options.maxFaceMarkers;
  context.noiseMm = options.noiseMm;
  context.minSpacingMm = options.candidates.minSpacingMm;
  context.minMotionMm = options.candidates.minMotionMm;
  context.seed = options.seed;
  context.shapeNames = scans.shapeNames;
  writeDesign(paths, design, context, force);

  int face = 0, head = 0;
  for (const DesignedMarker& m : design.markers) (m.role == MarkerRole::Face ? face : head)++;
  std::cout << "actor " << actor->name << ": " << face << " face + " << head
            << " head markers from " << design.candidateSites << " candidate sites ("
            << design.candidateUnits << " pairs and midline sites)\n"
            << "  expected weight RMSE " << std::setprecision(3) << std::sqrt(design.mse)
            << " on " << context.weightsSource << " (" << design.framesChosenOn
            << " frames, the choice's own), " << std::sqrt(design.mseHeldout) << " on "
            << context.heldOutSource << " (" << design.framesHeldOut
            << " frames the choice did not see), noise " << options.noiseMm << " mm\n"
            << "wrote " << paths.layout.string() << ", " << paths.tableMarkdown.string() << ", "
            << paths.tableCsv.string() << " and " << paths.report.string() << "\n";
  return 0;
}

}  // namespace markerlab::cli
