// markerlab-cli export-take and layout-from, as a script sees them: exit status, messages,
// and the files they write.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli/cli_run.h"
#include "temp_folder.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace {

using CliResult = markerlab::test::CliRun;
CliResult cli(const std::string& arguments) {
  return markerlab::test::runCli(arguments);
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class TakeCommands : public markerlab::test::TempFolderTest {};

const char* kHeads =
    "--head root-1 --head root-2 --head root-3 --head root-4 --head root-5 --head root-6";

}  // namespace

TEST_F(TakeCommands, ExportReducesToTheLayoutAndKeepsAnExistingFile) {
  MARKERLAB_REQUIRE_DATA(data);
  const std::string take = (data / "facial-sing" / "Facial-Sing.c3d").string();
  const std::string layout = (data / "facial-sing" / "facial-sing.layout.json").string();
  CliResult r = cli("export-take " + take + " --layout " + layout + " -o " + at("sel.trc"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "left out 1 markers the layout does not name: Unlabeled1")) << r.output;
  EXPECT_TRUE(has(r.output, "sel.trc: 37 markers, 3000 frames at 100 Hz")) << r.output;
  r = cli("info " + at("sel.trc"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "take, 37 markers, 3000 frames at 100 Hz")) << r.output;
  EXPECT_TRUE(has(r.output, "gaps: 751 invalid of 111000 samples")) << r.output;

  r = cli("export-take " + take + " --layout " + layout + " -o " + at("sel.trc"));
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "sel.trc: exists already; choose another name or pass --force"))
      << r.output;
  r = cli("export-take " + take + " -o " + at("sel.trc") + " --force");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "sel.trc: 38 markers, 3000 frames")) << r.output;
}

TEST_F(TakeCommands, ConvertsBetweenAllThreeFormats) {
  MARKERLAB_REQUIRE_DATA(data);
  const std::string take = (data / "c3d" / "sample02_pc_real.c3d").string();
  ASSERT_EQ(cli("export-take " + take + " -o " + at("a.csv")).status, 0);
  ASSERT_EQ(cli("export-take " + at("a.csv") + " -o " + at("b.c3d")).status, 0);
  ASSERT_EQ(cli("export-take " + at("b.c3d") + " -o " + at("c.trc")).status, 0);
  const CliResult r = cli("info " + at("c.trc"));
  EXPECT_TRUE(has(r.output, "take, 36 markers, 89 frames at 50 Hz")) << r.output;
  // The README's valid samples: 2976 of 3204.
  EXPECT_TRUE(has(r.output, "gaps: 228 invalid of 3204 samples")) << r.output;
}

TEST_F(TakeCommands, ExportFaultsNameTheFile) {
  MARKERLAB_REQUIRE_DATA(data);
  const std::string take = (data / "facial-sing" / "Facial-Sing.c3d").string();
  std::ofstream(at("other.layout.json"))
      << R"({"format": "markerlab-layout", "version": 1, "markers": [
    {"name": "root-1", "role": "head"}, {"name": "Brow_L", "role": "face"}]})";
  CliResult r =
      cli("export-take " + take + " --layout " + at("other.layout.json") + " -o " + at("x.c3d"));
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "other.layout.json: ")) << r.output;
  EXPECT_TRUE(has(r.output, "Brow_L")) << r.output;
  EXPECT_FALSE(fs::exists(at("x.c3d")));
  r = cli("export-take " + take + " -o " + at("x.bvh"));
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "x.bvh: unsupported take format '.bvh'")) << r.output;
  EXPECT_FALSE(fs::exists(at("x.bvh")));
  r = cli("export-take " + take);
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "export-take needs -o OUT.c3d|.trc|.csv")) << r.output;
  r = cli("export-take " + take + " -o " + at("y.c3d") + " --bogus");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "unknown option '--bogus' for export-take")) << r.output;
}

TEST_F(TakeCommands, LayoutFromFacialSingFindsTheReadmePairs) {
  MARKERLAB_REQUIRE_DATA(data);
  const std::string take = (data / "facial-sing" / "Facial-Sing.c3d").string();
  CliResult r = cli("layout-from " + take + " " + kHeads + " -o " + at("fs.layout.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "0 pairs from names, 16 from geometry")) << r.output;
  EXPECT_TRUE(has(r.output, "5 on the midline")) << r.output;
  EXPECT_TRUE(has(r.output, "left out: Unlabeled1: valid in only 35 of 3000 frames")) << r.output;
  r = cli("info " + at("fs.layout.json"));
  EXPECT_TRUE(has(r.output, "layout, 37 markers: 6 head, 31 face (13 left/right pairs, 5 midline)"))
      << r.output;
  EXPECT_TRUE(has(r.output, "section10-1             face  mirror section10-3")) << r.output;
  // The proposal is a layout analyze accepts: export with it.
  r = cli("export-take " + take + " --layout " + at("fs.layout.json") + " -o " + at("sel.csv"));
  EXPECT_EQ(r.status, 0) << r.output;
  r = cli("layout-from " + take + " " + kHeads + " -o " + at("fs.layout.json"));
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "exists already")) << r.output;
}

TEST_F(TakeCommands, LayoutFromWritesToStdoutAndNamesBadHeads) {
  MARKERLAB_REQUIRE_DATA(data);
  const std::string take = (data / "virtual-actors" / "A" / "performance.c3d").string();
  CliResult r = cli("layout-from " + take +
                    " --head HeadFront --head HeadTop --head Temple_L "
                    "--head Temple_R --head BehindEar_L --head BehindEar_R");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "\"format\": \"markerlab-layout\"")) << r.output;
  EXPECT_TRUE(has(r.output, "30 pairs from names, 0 from geometry")) << r.output;
  r = cli("layout-from " + take + " --head HeadFront --head Nope --head HeadTop");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "performance.c3d: head marker 'Nope' is not in the take")) << r.output;
  r = cli("layout-from " + take + " --head");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "--head needs a value")) << r.output;
}

TEST_F(TakeCommands, InfoNamesMarkersAsTheTakeUsesThemAndReportsEveryMarkersGaps) {
  MARKERLAB_REQUIRE_DATA(data);
  // sample04 labels most markers "Matt:...": info prints the names a layout must use (the
  // prefix is stripped when a take is loaded) and says once what was stripped.
  CliResult r = cli("info " + (data / "c3d" / "sample04_sub_labels.c3d").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "take, 114 markers, 333 frames at 60 Hz")) << r.output;
  EXPECT_TRUE(has(r.output, "units mm, 720 analog samples per frame")) << r.output;
  EXPECT_TRUE(has(r.output, "subject prefix 'Matt:' stripped from 90 of 114 labels")) << r.output;
  EXPECT_EQ(r.output.find("Matt:C7"), std::string::npos) << r.output;
  EXPECT_TRUE(
      has(r.output, "\n  C7                      88 invalid frames in 1 gaps, longest 88\n"))
      << r.output;
  // Unprefixed trajectories beside them stay as written.
  EXPECT_TRUE(has(r.output, "\n  RS                      333 invalid frames")) << r.output;
  // 37962 samples, 18209 valid (data/c3d/README.md).
  EXPECT_TRUE(has(r.output, "gaps: 19753 invalid of 37962 samples")) << r.output;

  // Without a prefix nothing is said of one; every marker has its line.
  r = cli("info " + (data / "facial-sing" / "Facial-Sing.c3d").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(has(r.output, "subject prefix")) << r.output;
  EXPECT_TRUE(has(r.output, "\n  root-1                  no gaps\n")) << r.output;
  EXPECT_TRUE(
      has(r.output, "\n  Unlabeled1              2965 invalid frames in 15 gaps, longest 865\n"))
      << r.output;
  EXPECT_TRUE(has(r.output, "gaps: 3716 invalid of 114000 samples")) << r.output;
}

TEST_F(TakeCommands, InfoRefusesUnknownC3dUnits) {
  MARKERLAB_REQUIRE_DATA(data);
  std::ifstream in(data / "c3d" / "sample01_Eb015pi.c3d", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  // The UNITS parameter record whose value is "mm  ": name length 5, a positive group id, the
  // name, the offset (2), type -1, 1 dimension of 4, then the text.
  std::size_t name = 0;
  while ((name = bytes.find("UNITS", name + 1)) != std::string::npos)
    if (bytes[name - 2] == 5 && bytes[name - 1] > 0 && bytes.compare(name + 10, 4, "mm  ") == 0)
      break;
  ASSERT_NE(name, std::string::npos);
  bytes.replace(name + 10, 4, "inch");
  std::ofstream(at("inches.c3d"), std::ios::binary) << bytes;
  const CliResult r = cli("info " + at("inches.c3d"));
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "inches.c3d: parameter block ")) << r.output;
  EXPECT_TRUE(has(r.output, "(POINT:UNITS): POINT:UNITS is 'inch' (expected mm, cm or m"))
      << r.output;
}

namespace {

const char* kCsvTake =
    "# rate_hz=50\nframe,a_X,a_Y,a_Z,b_X,b_Y,b_Z\n0,1,2,3,4,5,6\n1,1.5,2,3,4,5,6\n2,2,2,3,4,5,6\n";

}  // namespace

TEST_F(TakeCommands, InfoKnowsFilesByTheirContent) {
  write("take.csv", kCsvTake);
  CliResult r = cli("export-take " + at("take.csv") + " -o " + at("take.trc"));
  ASSERT_EQ(r.status, 0) << r.output;
  fs::rename(at("take.trc"), at("take.txt"));
  r = cli("info " + at("take.txt"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "take.txt: take, 2 markers, 3 frames at 50 Hz")) << r.output;

  write("notes.txt", "HIERARCHY\nROOT Hips\n");
  r = cli("info " + at("notes.txt"));
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.output, "notes.txt: unknown kind of file: text beginning 'HIERARCHY'"))
      << r.output;
}

TEST_F(TakeCommands, InfoPrintsTheWarningsOfAFileThatContradictsItself) {
  write("take.csv", kCsvTake);
  ASSERT_EQ(cli("export-take " + at("take.csv") + " -o " + at("take.c3d")).status, 0);
  // Header word 5 (bytes 9-10, Intel): last frame 20000, far past the file's 3 frames.
  std::fstream c3d(at("take.c3d"), std::ios::in | std::ios::out | std::ios::binary);
  c3d.seekp(8);
  const char lastFrame[2] = {static_cast<char>(20000 & 0xFF), static_cast<char>(20000 >> 8)};
  c3d.write(lastFrame, 2);
  c3d.close();
  const CliResult r = cli("info " + at("take.c3d"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "take.c3d: take, 2 markers, 3 frames at 50 Hz")) << r.output;
  EXPECT_TRUE(has(r.output, "warning: " + at("take.c3d") + ": ")) << r.output;
  EXPECT_TRUE(has(r.output, "POINT:FRAMES says 3 frames but header words 4-5 (frames 1..20000) "
                            "say 20000"))
      << r.output;
  EXPECT_TRUE(has(r.output, "read 3 frames (POINT:FRAMES)")) << r.output;
}
