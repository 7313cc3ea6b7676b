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
#include "io/temp_folder.h"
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
