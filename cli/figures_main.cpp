// markerlab-figures: the figures of a results.json, drawn without a window: per actor the
// error chart and the head with the best set, and the chart of every actor. The one
// command-line program that links Qt and VTK: markerlab-cli runs it for --figures, so that
// its own runs (analyze, merge on a cluster node) never map the GUI libraries.
// Exit status: 0 ok, 1 bad input, 2 internal error.
#include <QApplication>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <iostream>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "demo/demo_study.h"
#include "gui/design_figure.h"
#include "gui/figure_files.h"
#include "gui/figures.h"
#include "io/design_io.h"
#include "io/file_error.h"
#include "io/layout_io.h"
#include "io/results_io.h"
#include "io/study_io.h"

namespace {

namespace fs = std::filesystem;
using namespace markerlab;

const char* kUsage = R"(markerlab-figures )" MARKERLAB_VERSION R"( - the figures of MarkerLab results

Usage:
  markerlab-figures RESULTS.json|DIR [--force] [--quiet]
  markerlab-figures --design OUT.layout.json --study STUDY.json --actor NAME [--force] [--quiet]

Writes beside results.json, per actor, the error chart with every selector and the random
band (ACTOR.curve.svg, .pdf, .png: 85 x 65 mm, 300 dpi), the head with PFA's best set
(ACTOR.head.png), the best set's error per expression (ACTOR.shapes.svg, .pdf, .png; not for
a plain capture), and curves.svg/.pdf/.png with every actor. Reads the study results.json names (its scans and layouts). Needs an X display
(xvfb-run -a on a server). Keeps existing figures unless --force.
markerlab-cli analyze/demo/merge --figures run this program.

With --design: the head of a designed layout (markerlab-cli design --figures) on the actor's
neutral scan, every marker numbered as the rows of its table: OUT.head.png (2400 x 1000:
the right side, the front and the left side,
300 dpi), .svg and .pdf beside the layout.
)";

// The picture of a designed layout: the actor's scans from the study, the layout as written.
int drawDesignFigure(const fs::path& layoutPath, const fs::path& studyPath,
                     const std::string& actorName, bool force, bool quiet) {
  if (const std::string why = gui::figuresUnavailableReason(); !why.empty())
    throw InputError("--figures: " + why);
  const fs::path png = designOutputPaths(layoutPath).picture;
  const std::vector<fs::path> files = gui::designFigureFiles(png);
  if (!force)
    for (const fs::path& p : files)
      if (fs::exists(p)) throw FileError(p, "", "exists already; choose another name or pass --force");
  const Layout layout = readLayout(layoutPath);
  if (!quiet) std::cerr << "reading the study " << studyPath.string() << "\n";
  const Study study = readStudy(studyPath, nullptr, 0, {actorName});
  const Actor* actor = nullptr;
  for (const Actor& a : study.actors)
    if (a.name == actorName) actor = &a;
  if (!actor) throw FileError(studyPath, "actors", "no actor '" + actorName + "'");
  if (!actor->scans) throw FileError(studyPath, "actor '" + actorName + "'", "has no scans");
  for (const LayoutMarker& m : layout.markers)
    if (m.vertex && *m.vertex >= actor->scans->vertexCount())
      throw FileError(layoutPath, "marker '" + m.name + "'",
                      "sits on vertex " + std::to_string(*m.vertex) + ", but the neutral scan has " +
                          std::to_string(actor->scans->vertexCount()));
  int argc = 1;
  char name[] = "markerlab-figures";
  char* argv[] = {name, nullptr};
  if (!std::getenv("QT_QPA_PLATFORM")) setenv("QT_QPA_PLATFORM", "offscreen", 1);
  QApplication app(argc, argv);
  try {
    gui::writeDesignFigures(*actor->scans, layout, png);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--figures: ") + e.what());
  }
  std::cout << "wrote " << png.string() << " (and .svg, .pdf)\n";
  return 0;
}

int drawFigures(std::vector<std::string> args) {
  bool force = false, quiet = false;
  std::vector<std::string> paths;
  std::optional<std::string> design, designStudy, designActor;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--design" || a == "--study" || a == "--actor") {
      if (i + 1 >= args.size()) throw InputError(a + " needs a value (see markerlab-figures --help)");
      (a == "--design" ? design : a == "--study" ? designStudy : designActor) = args[++i];
    } else if (a == "--force")
      force = true;
    else if (a == "--quiet")
      quiet = true;
    else if (a.starts_with("--"))
      throw InputError("unknown option '" + a + "' (see markerlab-figures --help)");
    else
      paths.push_back(a);
  }
  if (design) {
    if (!designStudy || !designActor || !paths.empty())
      throw InputError("--design needs --study STUDY.json and --actor NAME and nothing else");
    return drawDesignFigure(*design, *designStudy, *designActor, force, quiet);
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
