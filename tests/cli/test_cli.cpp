// The command line as a script sees it: exit status and the message on stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "io/results_io.h"
#include "temp_folder.h"

namespace fs = std::filesystem;

// --figures exists only in a markerlab-cli built with the GUI (MARKERLAB_BUILD_GUI=ON).
#define MARKERLAB_REQUIRE_CLI_FIGURES() \
  if (!MARKERLAB_CLI_HAS_GUI) GTEST_SKIP() << "markerlab-cli built without the GUI: no --figures"

namespace {

using markerlab::test::CliRun;
CliRun run(const std::string& arguments) {
  return markerlab::test::runCli(arguments);
}

class Cli : public markerlab::test::TempFolderTest {};

const char* kLayout = R"({"format": "markerlab-layout", "version": 1, "markers": [
  {"name": "H1", "role": "head"}, {"name": "H2", "role": "head"}, {"name": "H3", "role": "head"},
  {"name": "Brow_L", "role": "face", "mirror": "Brow_R"},
  {"name": "Brow_R", "role": "face", "mirror": "Brow_L"},
  {"name": "Chin", "role": "face"}]})";

}  // namespace

TEST_F(Cli, VersionAndHelp) {
  const CliRun v = run("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.output.find("markerlab-cli 0.1.0"), std::string::npos) << v.output;
  const CliRun h = run("--help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.output.find("analyze STUDY.json --out DIR"), std::string::npos);
  EXPECT_EQ(run("frobnicate").status, 1);
}

TEST_F(Cli, MissingStudyFileIsBadInputNamingTheFile) {
  const CliRun r = run("analyze " + (dir_ / "nowhere.study.json").string() + " --out " +
                       (dir_ / "out").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("nowhere.study.json: no such file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "results.json"));
}

TEST_F(Cli, MalformedJsonNamesLineAndColumn) {
  const fs::path study =
      write("broken.study.json", "{\n  \"format\": \"markerlab-study\",\n  \"version\": 1,,\n}\n");
  const CliRun r = run("analyze " + study.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("broken.study.json: line 3 column"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("malformed JSON"), std::string::npos) << r.output;
}

TEST_F(Cli, LayoutMarkerMissingFromATakeNamesMarkerAndTake) {
  write("a.layout.json", kLayout);
  // The take lacks Chin.
  std::string csv = "frame";
  for (const char* m : {"H1", "H2", "H3", "Brow_L", "Brow_R"})
    for (const char* a : {"_X", "_Y", "_Z"}) csv += std::string(",") + m + a;
  csv += "\n";
  for (int f = 0; f < 5; ++f) {
    csv += std::to_string(f);
    for (int c = 0; c < 15; ++c) csv += ',' + std::to_string(c * 10 + f);
    csv += "\n";
  }
  write("take.csv", csv);
  const fs::path study = write("s.study.json", R"({"format": "markerlab-study", "version": 1,
    "actors": [{"name": "A", "layout": "a.layout.json", "takes": ["take.csv"]}]})");
  const CliRun r = run("analyze " + study.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("layout marker 'Chin' is missing from take"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("take.csv"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "results.json"));
}

TEST_F(Cli, AFaultInALaterActorsFileStopsTheRunBeforeAnyAnalysis) {
  // analyze reads the actors one at a time, each again just before its analysis; every actor's
  // files are checked first, so a fault in the last one is found before the first one's work.
  write("a.layout.json", kLayout);
  auto take = [](bool withChin) {
    std::string csv = "frame";
    for (const char* m : {"H1", "H2", "H3", "Brow_L", "Brow_R", "Chin"}) {
      if (!withChin && std::string(m) == "Chin") continue;
      for (const char* a : {"_X", "_Y", "_Z"}) csv += std::string(",") + m + a;
    }
    csv += "\n";
    for (int f = 0; f < 5; ++f) {
      csv += std::to_string(f);
      for (int c = 0; c < (withChin ? 18 : 15); ++c) csv += ',' + std::to_string(c * 10 + f);
      csv += "\n";
    }
    return csv;
  };
  write("good.csv", take(true));
  write("bad.csv", take(false));
  const fs::path study = write("s.study.json", R"({"format": "markerlab-study", "version": 1,
    "actors": [{"name": "A", "layout": "a.layout.json", "takes": ["good.csv"]},
               {"name": "B", "layout": "a.layout.json", "takes": ["bad.csv"]}]})");
  const CliRun r = run("analyze " + study.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("layout marker 'Chin' is missing from take"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("bad.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("checking: loading actor B"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("actor A: stabilising"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "results.json"));
}

TEST_F(Cli, FailedAnalysisKeepsTheEarlierResultsEvenWithForce) {
  // A take whose head markers are never all seen: the analysis fails after the study has
  // loaded. The results of an earlier run stay as they were, and no temporary file is left.
  write("a.layout.json", kLayout);
  std::string csv = "frame";
  for (const char* m : {"H1", "H2", "H3", "Brow_L", "Brow_R", "Chin"})
    for (const char* a : {"_X", "_Y", "_Z"}) csv += std::string(",") + m + a;
  csv += "\n";
  for (int f = 0; f < 5; ++f) {
    csv += std::to_string(f) + ",NaN,NaN,NaN";  // H1 missing throughout
    for (int c = 3; c < 18; ++c) csv += ',' + std::to_string(c * 10 + f);
    csv += "\n";
  }
  write("take.csv", csv);
  const fs::path study = write("s.study.json", R"({"format": "markerlab-study", "version": 1,
    "actors": [{"name": "A", "layout": "a.layout.json", "takes": ["take.csv"]}]})");
  fs::create_directories(dir_ / "out");
  write("out/results.json", "earlier results\n");
  write("out/curve.csv", "earlier curve\n");
  const CliRun r =
      run("analyze " + study.string() + " --out " + (dir_ / "out").string() + " --force --quiet");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("no frame has 3 valid head markers"), std::string::npos) << r.output;
  std::ifstream results(dir_ / "out" / "results.json"), curve(dir_ / "out" / "curve.csv");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(results)), {}), "earlier results\n");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(curve)), {}), "earlier curve\n");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "out")) ++files, (void)e;
  EXPECT_EQ(files, 2);
}

TEST_F(Cli, InterruptedAnalysisLeavesNoResults) {
  // SIGINT while the demo runs (far more restarts than 4 s allow): results.json and curve.csv
  // are not written, and no temporary file is left beside the study.
  const fs::path out = dir_ / "interrupted";
  const std::string command = "timeout -s INT 4 " + std::string(MARKERLAB_CLI) + " demo --out " +
                              out.string() + " --restarts 1000000 --quiet";
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 124) << "timeout reports that it had to interrupt the run";
  EXPECT_FALSE(fs::exists(out / "results.json"));
  EXPECT_FALSE(fs::exists(out / "curve.csv"));
  if (fs::exists(out)) {
    for (const auto& e : fs::directory_iterator(out))
      EXPECT_EQ(e.path().filename(), "study") << e.path();
  }
}

TEST_F(Cli, NonReciprocalMirrorNamesTheLayoutFileAndTheMarkers) {
  std::string layout = kLayout;
  layout.replace(layout.find("\"mirror\": \"Brow_L\""), 18, "\"mirror\": \"Chin\"  ");
  const fs::path path = write("bad.layout.json", layout);
  const CliRun r = run("info " + path.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("bad.layout.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not reciprocal"), std::string::npos) << r.output;
}

TEST_F(Cli, BadOptionValueIsBadInput) {
  const CliRun r = run("demo --out " + (dir_ / "o").string() + " --restarts many");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--restarts expects a whole number, got 'many'"), std::string::npos)
      << r.output;
}

// PFA and the random band, two folds: what the round trip of the written study needs, without
// greedy's search (as deterministic, checked on the virtual actors and by the cluster tests),
// which was most of the time of the two analyses.
const std::string kDemoRun = " --restarts 5 --k-max 6 --selectors pfa,random --quiet";

TEST_F(Cli, DemoWritesStudyAndResultsAndKeepsThemUnlessForced) {
  const fs::path out = dir_ / "demo";
  const CliRun r = run("demo --out " + out.string() + kDemoRun);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "results.json"));
  EXPECT_TRUE(fs::exists(out / "curve.csv"));
  EXPECT_TRUE(fs::exists(out / "study" / "demo.study.json"));
  // The written study is a real study: info reads it back.
  const CliRun info = run("info " + (out / "study" / "demo.study.json").string());
  EXPECT_EQ(info.status, 0) << info.output;
  EXPECT_NE(info.output.find("3 actors"), std::string::npos) << info.output;
  // A second run must not overwrite what the first wrote...
  const auto before = fs::last_write_time(out / "results.json");
  const CliRun again = run("demo --out " + out.string() + kDemoRun);
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.output.find("exists already"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(out / "results.json"), before);
  // ...unless asked to; and analysing the written study gives the same results file.
  const CliRun analyzed = run("analyze " + (out / "study" / "demo.study.json").string() +
                              " --out " + (dir_ / "again").string() + kDemoRun);
  ASSERT_EQ(analyzed.status, 0) << analyzed.output;
  std::ifstream a(out / "curve.csv"), b(dir_ / "again" / "curve.csv");
  const std::string ca((std::istreambuf_iterator<char>(a)), {}),
      cb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ca, cb);
  EXPECT_FALSE(ca.empty());
}

namespace {

using markerlab::test::haveDisplay;
using markerlab::test::pngSize;
using markerlab::test::slurp;

}  // namespace

TEST_F(Cli, InfoSummarisesSavedResults) {
  const fs::path out = dir_ / "demo";
  const CliRun r = run("demo --out " + out.string() + " --restarts 5 --seed 3 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const CliRun info = run("info " + (out / "results.json").string());
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_NE(info.output.find("3 actors, 5 restarts, seed 3, solver bounded"), std::string::npos)
      << info.output;
  EXPECT_NE(
      info.output.find("study " + (out / "study" / "demo.study.json").lexically_normal().string()),
      std::string::npos)
      << info.output;
  // The best set of each actor, as analyze printed it.
  for (const char* actor : {"Ada", "Ben", "Cleo"}) {
    const std::string line = std::string("actor ") + actor + ":";
    const auto at = info.output.find(line);
    ASSERT_NE(at, std::string::npos) << info.output;
    const auto analysed = r.output.find(line);
    ASSERT_NE(analysed, std::string::npos) << r.output;
    const auto bestAt = r.output.find("best set (rmse <= 0.05, from ", analysed);
    ASSERT_NE(bestAt, std::string::npos) << r.output;
    const std::string best = r.output.substr(bestAt, r.output.find('\n', bestAt) - bestAt);
    EXPECT_NE(info.output.find(best, at), std::string::npos) << best << "\n" << info.output;
  }
}

TEST_F(Cli, FiguresAreWrittenPerActorNextToTheResults) {
  MARKERLAB_REQUIRE_CLI_FIGURES();
  if (!haveDisplay()) GTEST_SKIP() << "no X display: run the tests under xvfb-run";
  const fs::path out = dir_ / "figures";
  const CliRun r = run("demo --out " + out.string() + " --restarts 5 --quiet --figures");
  ASSERT_EQ(r.status, 0) << r.output;
  // Per actor the curve (3 formats), the head and the per-expression bars (3); all actors' curves.
  EXPECT_NE(r.output.find("wrote 24 figures"), std::string::npos) << r.output;
  for (const std::string actor : {"Ada", "Ben", "Cleo"}) {
    SCOPED_TRACE(actor);
    const std::string svg = slurp(out / (actor + ".curve.svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find(actor), std::string::npos);  // the legend names the actor
    const std::string pdf = slurp(out / (actor + ".curve.pdf"));
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
    // 85 x 65 mm at 300 dpi.
    EXPECT_EQ(pngSize(out / (actor + ".curve.png")), std::make_pair(1004, 768));
    EXPECT_EQ(pngSize(out / (actor + ".head.png")), std::make_pair(1600, 1200));
    // Every selector and the random band on the curve, by the names the legend gives them.
    for (const char* entry : {"PFA", "greedy", "random", "Best set"})
      EXPECT_NE(svg.find(entry), std::string::npos) << entry;
    // The best set's per-expression bars: the shapes by name, the axis saying what is measured.
    const std::string shapes = slurp(out / (actor + ".shapes.svg"));
    EXPECT_NE(shapes.find("jawOpen"), std::string::npos);
    EXPECT_NE(shapes.find("Weight RMSE vs. all markers"), std::string::npos);
    EXPECT_EQ(slurp(out / (actor + ".shapes.pdf")).rfind("%PDF-", 0), 0u);
    EXPECT_EQ(pngSize(out / (actor + ".shapes.png")).first, 1004);  // one column, 300 dpi
  }
  const std::string all = slurp(out / "curves.svg");
  for (const char* actor : {"Ada", "Ben", "Cleo"}) EXPECT_NE(all.find(actor), std::string::npos);
  EXPECT_EQ(pngSize(out / "curves.png"), std::make_pair(1004, 768));
  // Figures are kept like results: a second run without --force changes nothing.
  const auto before = fs::last_write_time(out / "Ada.head.png");
  fs::remove(out / "results.json");
  const CliRun again = run("analyze " + (out / "study" / "demo.study.json").string() + " --out " +
                           out.string() + " --restarts 5 --quiet --figures");
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.output.find("exists already"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(out / "Ada.head.png"), before);
  // The per-expression bars are kept too: with every other figure gone, they alone refuse.
  std::vector<fs::path> others;
  for (const fs::directory_entry& e : fs::directory_iterator(out))
    if (const std::string ext = e.path().extension().string();
        (ext == ".svg" || ext == ".pdf" || ext == ".png") && e.path().filename() != "Ada.shapes.png")
      others.push_back(e.path());
  for (const fs::path& p : others) fs::remove(p);
  const CliRun shapes = run("analyze " + (out / "study" / "demo.study.json").string() + " --out " +
                            out.string() + " --restarts 5 --quiet --figures");
  EXPECT_EQ(shapes.status, 1);
  EXPECT_NE(shapes.output.find("Ada.shapes.png"), std::string::npos) << shapes.output;
  EXPECT_NE(shapes.output.find("exists already"), std::string::npos) << shapes.output;
}

TEST_F(Cli, FiguresWithoutADisplayAreRefusedBeforeTheRun) {
  MARKERLAB_REQUIRE_CLI_FIGURES();
  const fs::path out = dir_ / "nodisplay";
  const CliRun r = markerlab::test::runCli(
      "demo --out " + out.string() + " --restarts 5 --quiet --figures", "env -u DISPLAY");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--figures: the head figure is rendered with OpenGL and needs an X "
                          "display"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("xvfb-run"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "results.json"));  // refused before any work
}

// bench --frames: every performance take (one per demo actor) is played forward and back to
// the asked length, and the analysis runs on that.
TEST_F(Cli, BenchExtendsEveryPerformanceTakeToTheFramesAsked) {
  const CliRun r = run("bench --restarts 2 --k-max 3 --threads 1 --frames 250");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("750 performance frames (each take extended to 250)"), std::string::npos)
      << r.output;
  for (const char* actor : {"Ada", "Ben", "Cleo"})
    EXPECT_NE(r.output.find(std::string("\n") + actor + " "), std::string::npos) << r.output;
  EXPECT_EQ(run("bench --frames 0").status, 1);
}

// bench --scale: one row per cell, each with the face markers, frames and restarts it was
// asked for (the demo's first actor has 62 face markers: 80 are its own plus 9 blended pairs),
// its stages and a peak memory of its own process; a malformed cell is refused.
TEST_F(Cli, BenchScaleRunsEveryCellAtItsSize) {
  const CliRun r = run("bench --scale --scale-cells 80:300:3,0:0:2 --k-max 3 --threads 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("machine: cpu "), std::string::npos) << r.output;
  std::vector<std::vector<double>> rows;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::vector<double> row;
    for (double x; fields >> x;) row.push_back(x);
    if (row.size() == 14) rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 2u) << r.output;
  EXPECT_EQ(rows[0][0], 80);
  EXPECT_EQ(rows[0][1], 300);  // the demo actor's one performance take
  EXPECT_EQ(rows[0][2], 3);
  EXPECT_EQ(rows[0][6], 2);  // k = 2, 3
  EXPECT_EQ(rows[1][0], 62);
  EXPECT_EQ(rows[1][2], 2);
  for (const auto& row : rows) EXPECT_GT(row[13], 1.0);  // peak MiB of the cell's process
  EXPECT_EQ(run("bench --scale-cells 80:300").status, 1);
  EXPECT_EQ(run("bench --scale --frames 300").status, 1);
}

TEST_F(Cli, EvaluateGivesTheNumbersAnalyzeGaveItsSets) {
  using namespace markerlab;
  const fs::path out = dir_ / "demo";
  const CliRun r = run("demo --out " + out.string() + " --restarts 5 --seed 3 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const ResultsFile results = readResults(out / "results.json");
  const ActorAnalysis& ada = results.analysis.actors.at(0);
  const std::vector<SelectedSet>* greedy = ada.selection("greedy");
  ASSERT_NE(greedy, nullptr);
  const SelectedSet& set = greedy->at(9);
  // The set as a layout of face markers alone (midline: evaluate needs no mirrors).
  std::string layout = R"({"format": "markerlab-layout", "version": 1, "markers": [)";
  for (std::size_t i = 0; i < set.faceMarkers.size(); ++i)
    layout += std::string(i ? "," : "") + R"({"name": ")" + ada.faceMarkerNames[set.faceMarkers[i]] +
              R"(", "role": "face"})";
  layout += "]}";
  write("set.layout.json", layout);
  const fs::path evaluation = dir_ / "evaluation";
  const CliRun e = run("evaluate " + (out / "study" / "demo.study.json").string() + " --layout " +
                       (dir_ / "set.layout.json").string() + " --restarts 5 --seed 3 --quiet --out " +
                       evaluation.string());
  ASSERT_EQ(e.status, 0) << e.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(evaluation / "evaluation.json"));
  EXPECT_EQ(j["format"], "markerlab-evaluation");
  const nlohmann::json& compared = j["actors"][0]["compared"][0];
  EXPECT_EQ(j["actors"][0]["name"], "Ada");
  EXPECT_EQ(compared["count"], set.faceMarkers.size());
  // The same set on the same frames with the same solver: the same bits.
  EXPECT_EQ(compared["mse"].get<double>(), set.error);
  for (std::size_t s = 0; s < set.shapeRmse.size(); ++s)
    EXPECT_EQ(compared["shape_rmse"][ada.savedShapeNames[s]].get<double>(), set.shapeRmse[s]);
  const double percentile = compared["random_percentile"].get<double>();
  EXPECT_GE(percentile, 0.0);
  EXPECT_LE(percentile, 100.0);
  // analyze --compare puts the same layout on the curves with the same numbers. A compared
  // layout is scored from the prepared actor and the random draws of its own size alone,
  // whatever the selectors and the sweep: greedy's search and most of the sweep (and so of the
  // band's counts), a second whole analysis, are left out.
  const fs::path withLayout = dir_ / "compared";
  const CliRun c = run("analyze " + (out / "study" / "demo.study.json").string() + " --compare " +
                       (dir_ / "set.layout.json").string() +
                       " --selectors pfa,random --k-max 6 --restarts 5 --seed 3 --quiet --out " +
                       withLayout.string());
  ASSERT_EQ(c.status, 0) << c.output;
  const nlohmann::json written = nlohmann::json::parse(std::ifstream(withLayout / "results.json"));
  const nlohmann::json& onCurve = written["actors"][0]["compared"][0];
  EXPECT_EQ(onCurve["mse"].get<double>(), set.error);
  EXPECT_EQ(onCurve["mse_heldout"].get<double>(), compared["mse_heldout"].get<double>());
  EXPECT_EQ(onCurve["random_percentile"].get<double>(), percentile);
  // A layout marker the actor does not have: exit 1, naming the marker and the file.
  write("bad.layout.json", R"({"format": "markerlab-layout", "version": 1, "markers": [
    {"name": "Chin", "role": "face"}, {"name": "NoSuchMarker", "role": "face"}]})");
  const CliRun bad = run("evaluate " + (out / "study" / "demo.study.json").string() +
                         " --layout " + (dir_ / "bad.layout.json").string() + " --quiet");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("bad.layout.json"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("'NoSuchMarker'"), std::string::npos) << bad.output;
}
