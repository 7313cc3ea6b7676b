// markerlab-cli merge OUT_DIR PART_DIR...: the results of a study analysed in parts, one actor
// per task of a cluster job (`analyze --actor`), joined into the results of the whole study.
#include <filesystem>
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "core/util/error.h"
#include "figures_process.h"
#include "io/file_error.h"
#include "io/results_io.h"
#include "io/results_merge.h"
#include "io/text_util.h"

namespace markerlab::cli {

namespace fs = std::filesystem;

int mergeCommand(std::vector<std::string> args) {
  const bool force = takeFlag(args, "--force");
  const bool figures = takeFlag(args, "--figures");
  const bool quiet = takeFlag(args, "--quiet");
  const bool allowMissing = takeFlag(args, "--allow-missing");
  for (const std::string& a : args)
    if (a.starts_with("--")) usageError("merge: unknown option '" + a + "'");
  if (args.size() < 2) usageError("merge needs OUT_DIR and at least one PART_DIR");
  const fs::path out = args[0];
  const std::vector<fs::path> parts(args.begin() + 1, args.end());
  if (figures) requireFigures();
  if (!force && fs::exists(out / "results.json"))
    throw FileError(out / "results.json", "", "exists already; choose another folder or pass --force");
  const MergedResults merged = mergeResults(parts, out);
  // A failed array task leaves its actor out: say so rather than write a study that is not whole.
  if (!merged.missing.empty() && !allowMissing)
    throw InputError("merge: the parts hold " + std::to_string(merged.actors.size()) + " of the " +
                     std::to_string(merged.actors.size() + merged.missing.size()) +
                     " actors of " + merged.study + "; missing: " +
                     text_util::joinNames(merged.missing) +
                     " (analyse them, or pass --allow-missing to merge the others)");
  if (figures && !force) refuseExistingFigures(merged.actors, out);
  writeResultsFiles(out, merged.resultsJson, merged.curveCsv, force);
  std::cout << "merged " << merged.actors.size() << " actors from " << parts.size()
            << " parts into " << (out / "results.json").string() << " and "
            << (out / "curve.csv").string() << "\n";
  if (!merged.missing.empty())
    std::cerr << "markerlab-cli: warning: not merged (no part holds them): "
              << text_util::joinNames(merged.missing) << "\n";
  if (!figures) return 0;
  if (!quiet) std::cerr << "rendering the figures\n";
  return drawFigures(out / "results.json", quiet);
}

}  // namespace markerlab::cli
