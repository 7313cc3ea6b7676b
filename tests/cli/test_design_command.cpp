// markerlab-cli design: what it writes, and the faults it refuses with exit status 1 and a
// message naming the file and the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "cli/cli_run.h"
#include "io/layout_io.h"
#include "temp_folder.h"
#include "test_data.h"

using markerlab::test::runCli;

namespace {

class DesignCommand : public markerlab::test::TempFolderTest {
 protected:
  std::string study(const std::filesystem::path& data) const {
    return (data / "virtual-actors" / "virtual.study.json").string();
  }
};

}  // namespace

TEST_F(DesignCommand, WritesAPlacedLayoutTablesAndReportAndRefusesToOverwrite) {
  MARKERLAB_REQUIRE_DATA(data);
  const auto out = dir_ / "A.layout.json";
  const std::string args = "design " + study(data) +
                           " --actor A --markers 8 --screen-frames 40 -o " + out.string() +
                           " --quiet";
  const auto r = runCli(args);
  ASSERT_EQ(r.status, 0) << r.output;
  const markerlab::Layout layout = markerlab::readLayout(out);
  EXPECT_EQ(layout.faceMarkers().size(), 8u);
  EXPECT_EQ(layout.headMarkers().size(), 6u);  // A's own head markers, kept
  const auto j = nlohmann::json::parse(std::ifstream(out));
  for (const auto& m : j["markers"]) {
    ASSERT_TRUE(m.contains("vertex")) << m.dump();
    ASSERT_EQ(m["position"].size(), 3u) << m.dump();
  }
  EXPECT_TRUE(std::filesystem::exists(dir_ / "A.table.md"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "A.table.csv"));
  const auto report = nlohmann::json::parse(std::ifstream(dir_ / "A.report.json"));
  EXPECT_EQ(report["face_markers"], 8);
  EXPECT_GT(report["held_out"]["rmse"].get<double>(), 0.0);

  const auto again = runCli(args);
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.output.find(out.string() + ": exists already"), std::string::npos)
      << again.output;
}

// --figures: markerlab-figures draws OUT.head.png/.svg/.pdf after the layout is written; the
// numbers on the picture are checked in the GUI tests (DesignGui.FigureNumbers...).
TEST_F(DesignCommand, FiguresDrawTheNumberedHeadBesideTheLayout) {
  MARKERLAB_REQUIRE_DATA(data);
  if (!MARKERLAB_CLI_HAS_GUI) GTEST_SKIP() << "markerlab-cli built without the GUI: no --figures";
  if (!markerlab::test::haveDisplay()) GTEST_SKIP() << "no X display: run the tests under xvfb-run";
  const auto out = dir_ / "A.layout.json";
  const std::string args = "design " + study(data) +
                           " --actor A --markers 8 --screen-frames 40 --pfa-restarts 20 -o " +
                           out.string() + " --quiet --figures";
  const auto r = runCli(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("A.head.png (and .svg, .pdf)"), std::string::npos) << r.output;
  EXPECT_EQ(markerlab::test::pngSize(dir_ / "A.head.png"), std::make_pair(2400, 1000));
  EXPECT_NE(markerlab::test::slurp(dir_ / "A.head.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(markerlab::test::slurp(dir_ / "A.head.pdf").rfind("%PDF-", 0), 0u);
  // The layout comes first: the figure refuses to replace itself as the layout does.
  std::filesystem::remove(out);
  std::filesystem::remove(dir_ / "A.table.md");
  std::filesystem::remove(dir_ / "A.table.csv");
  std::filesystem::remove(dir_ / "A.report.json");
  const auto again = runCli(args);
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.output.find((dir_ / "A.head.png").string() + ": exists already"),
            std::string::npos)
      << again.output;
  EXPECT_FALSE(std::filesystem::exists(out)) << "refused before the work";
}

TEST_F(DesignCommand, UnknownActorNamesTheStudyAndItsActors) {
  MARKERLAB_REQUIRE_DATA(data);
  const auto r = runCli("design " + study(data) + " --actor Z --markers 8 -o " +
                        (dir_ / "Z.layout.json").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find(study(data) + ": actors: no actor 'Z' (the study has A, B, C)"),
            std::string::npos)
      << r.output;
}

TEST_F(DesignCommand, WeightsWithOtherShapesNameTheFileAndTheShape) {
  MARKERLAB_REQUIRE_DATA(data);
  // Each file, and what the message must say after "FILE: header: ".
  const std::pair<std::string, std::string> cases[] = {
      {"frame,jawOpen,smile\n0,0.5,0.1\n", "shape 'smile' is not among the actor's 47 scan shapes"},
      {"frame,jawOpen\n0,0.5\n",
       "no column for the scan shape 'browDown_L' (1 columns for 47 shapes)"}};
  int n = 0;
  for (const auto& [text, message] : cases) {
    // Appended, not "w" + std::to_string(...): GCC 12's -Wrestrict misfires on literal + string&&.
    std::string name = "w";
    name += std::to_string(++n);
    name += ".weights.csv";
    const auto file = write(name, text);
    const auto r = runCli("design " + study(data) + " --actor A --markers 8 --weights " +
                          file.string() + " -o " + (dir_ / "A.layout.json").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find(file.string() + ": header: " + message), std::string::npos) << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "A.layout.json"));
}

TEST_F(DesignCommand, AnActorWithoutScansIsRefused) {
  MARKERLAB_REQUIRE_DATA(data);
  const std::string sing = (data / "facial-sing" / "facial-sing.study.json").string();
  const auto r = runCli("design " + sing + " --actor " + "FacialSing --markers 8 -o " +
                        (dir_ / "F.layout.json").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find(sing), std::string::npos) << r.output;
}

// Refused before any work: no design files appear.
TEST_F(DesignCommand, FiguresWithoutADisplayAndAnUnknownSelectorAreRefusedFirst) {
  MARKERLAB_REQUIRE_DATA(data);
  const auto out = dir_ / "A.layout.json";
  const std::string args = "design " + study(data) + " --actor A --markers 8 -o " + out.string();
  if (MARKERLAB_CLI_HAS_GUI) {
    const auto r = runCli(args + " --figures", "env -u DISPLAY");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("--figures: the head figure is rendered with OpenGL and needs an X "
                            "display"),
              std::string::npos)
        << r.output;
  }
  const auto bad = runCli(args + " --selector kmeans");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--selector must be best, greedy or pfa, not 'kmeans'"),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(DesignHelp, TheUsageListsDesign) {
  const auto r = runCli("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("markerlab-cli design STUDY.json --actor NAME --markers N -o "
                          "OUT.layout.json"),
            std::string::npos);
}
