// markerlab-figures: the figures of a results.json, drawn without a window: per actor the
// error chart and the head with the best set, and the chart of every actor. The one
// command-line program that links Qt and VTK: markerlab-cli runs it for --figures, so that
// its own runs (analyze, merge on a cluster node) never map the GUI libraries.
// Exit status: 0 ok, 1 bad input, 2 internal error.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "demo/demo_study.h"
#include "gui/figure_files.h"
#include "gui/figures.h"
#include "io/file_error.h"
#include "io/results_io.h"
#include "io/study_io.h"

namespace {

namespace fs = std::filesystem;
using namespace markerlab;

const char* kUsage = R"(markerlab-figures )" MARKERLAB_VERSION R"( - the figures of MarkerLab results

Usage:
  markerlab-figures RESULTS.json|DIR [--force] [--quiet]

Writes beside results.json, per actor, the error chart with every selector and the random
band (ACTOR.curve.svg, .pdf, .png: 85 x 65 mm, 300 dpi), the head with PFA's best set
(ACTOR.head.png), the best set's error per expression (ACTOR.shapes.svg, .pdf, .png; not for
a plain capture), and curves.svg/.pdf/.png with every actor. Reads the study results.json names (its scans and layouts). Needs an X display
(xvfb-run -a on a server). Keeps existing figures unless --force.
markerlab-cli analyze/demo/merge --figures run this program.
)";

int drawFigures(std::vector<std::string> args) {
  bool force = false, quiet = false;
  std::vector<std::string> paths;
  for (const std::string& a : args) {
    if (a == "--force")
      force = true;
    else if (a == "--quiet")
      quiet = true;
    else if (a.starts_with("--"))
      throw InputError("unknown option '" + a + "' (see markerlab-figures --help)");
    else
      paths.push_back(a);
  }
  if (paths.size() != 1) throw InputError("expected one RESULTS.json (see markerlab-figures --help)");
  std::error_code ec;
  const fs::path results = fs::is_directory(paths[0], ec) ? fs::path(paths[0]) / "results.json"
                                                          : fs::path(paths[0]);
  if (const std::string why = gui::figuresUnavailableReason(); !why.empty())
    throw InputError("--figures: " + why);
  const ResultsFile saved = readResults(results);
  std::vector<std::string> actors;
  for (const ActorAnalysis& a : saved.analysis.actors) actors.push_back(a.name);
  if (saved.study.empty())
    throw FileError(results, "study", "is missing: the head figures need the study's scans");
  const fs::path folder = results.parent_path().empty() ? fs::path(".") : results.parent_path();
  if (!force)
    for (const fs::path& p : gui::figureFiles(actors, folder))
      if (fs::exists(p))
        throw FileError(p, "", "exists already; choose another folder or pass --force");
  if (!quiet) std::cerr << "reading the study " << saved.study << "\n";
  // Only the actors the results hold: the figures of one part of a cluster job read one actor.
  const Study study = saved.study == kBuiltinDemoStudy ? makeDemoStudy()
                                                       : readStudy(saved.study, nullptr, 0, actors);
  const StudyAnalysis analysis = resultsForStudy(saved, results, study);
  std::vector<fs::path> written;
  try {
    written = gui::writeFigures(study, analysis, folder);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--figures: ") + e.what());
  }
  std::cout << "wrote " << written.size() << " figures in " << folder.string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
      std::cout << kUsage;
      return args.empty() ? 1 : 0;
    }
    return drawFigures(args);
  } catch (const InputError& e) {
    std::cerr << "markerlab-figures: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "markerlab-figures: internal error: " << e.what() << "\n";
    return 2;
  }
}
