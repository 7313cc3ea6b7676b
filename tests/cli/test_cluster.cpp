// A study run on a cluster (docs/cluster.md): `analyze --actor` per task, `merge` after, and
// a markerlab-cli that loads no GUI library on the nodes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_run.h"
#include "demo/demo_study.h"
#include "io/sha256.h"
#include "io/study_io.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
using markerlab::test::CliRun;
using markerlab::test::runCli;
using Json = nlohmann::ordered_json;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::string commandOutput(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  pclose(pipe);
  return out;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The demo study's files (actors Ada, Ben, Cleo), written once per test.
class Cluster : public markerlab::test::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    study_ = markerlab::writeStudyFiles(markerlab::makeDemoStudy(), dir_ / "study", "demo");
  }
  // analyze of the study into dir_/out with the given options; asserts success.
  void analyze(const std::string& out, const std::string& options) {
    const CliRun r = runCli("analyze " + study_.string() + " --out " + at(out) + " --quiet " + options);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  Json results(const std::string& folder) {
    return Json::parse(slurp(dir_ / folder / "results.json"));
  }
  void writeJson(const std::string& folder, const Json& j) {
    fs::create_directories(dir_ / folder);
    std::ofstream(dir_ / folder / "results.json") << j.dump(2) << "\n";
  }
  CliRun merge(const std::string& arguments) { return runCli("merge " + arguments); }
  fs::path study_;
};

// The small settings of the cluster tests: PFA and the random band, two folds, few restarts
// (greedy, the slowest selector, is as deterministic per actor and its sets pass as a whole).
const std::string kRun = "--restarts 5 --seed 3 --k-max 6 --selectors pfa,random --random-draws 10";
const std::string kCheap = "--restarts 2 --k-max 3 --selectors pfa --folds 1";

}  // namespace

// The merge of per-actor runs is the whole-study run: the same results.json byte for byte
// (each actor alone gets the same seeds as in the study: they are per actor, not per place)
// and the same curve.csv, with the parts given in any order and the actors in the study's.
TEST_F(Cluster, MergeOfPerActorRunsIsTheWholeStudyRun) {
  analyze("whole", kRun);
  analyze("part-ada", kRun + " --actor Ada");
  analyze("part-ben-cleo", kRun + " --actor Cleo --actor Ben");
  EXPECT_EQ(results("part-ben-cleo")["actors"][0]["name"], "Ben");  // the study's order
  const CliRun m = merge(at("merged") + " " + at("part-ben-cleo") + " " + at("part-ada") +
                         "/results.json");
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_TRUE(contains(m.output, "merged 3 actors from 2 parts")) << m.output;
  const Json whole = results("whole"), merged = results("merged");
  EXPECT_EQ(merged["actors"].dump(2), whole["actors"].dump(2));
  EXPECT_EQ(slurp(dir_ / "merged" / "results.json"), slurp(dir_ / "whole" / "results.json"));
  const std::string curve = slurp(dir_ / "whole" / "curve.csv");
  EXPECT_EQ(slurp(dir_ / "merged" / "curve.csv"), curve);
  // The curve carries every selector's rows (so the merge wrote more than the PFA sweep).
  for (const char* selector : {",pfa,", ",random_median,", ",random_p90,"})
    EXPECT_TRUE(contains(curve, selector)) << selector;
  // The study's bytes as they were read, in every part.
  EXPECT_EQ(whole["study_sha256"], markerlab::fileSha256(study_));
  EXPECT_EQ(whole["study_files_sha256"], markerlab::studyFilesSha256(study_));
  EXPECT_EQ(whole["study"], "../study/demo.study.json");
  // Fields merge does not know (another version's) pass through whole.
  Json extended = results("part-ada");
  extended["actors"][0]["consensus_rank"] = {{"count", 3}, {"markers", {"Chin"}}};
  writeJson("part-ada-extended", extended);
  const CliRun again = merge(at("merged2") + " " + at("part-ada-extended") + " " + at("part-ben-cleo"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(results("merged2")["actors"][0]["consensus_rank"], extended["actors"][0]["consensus_rank"]);
}

TEST_F(Cluster, MergeRefusesPartsOfAnotherRunNamingThePartAndTheField) {
  analyze("ada", kCheap + " --actor Ada");
  analyze("ben", kCheap + " --actor Ben");
  analyze("ada-seed4", kCheap + " --actor Ada --seed 4");
  struct Case {
    std::string parts, message;
  };
  Json otherTool = results("ben");
  otherTool["tool"] = "markerlab 0.0.9";
  writeJson("other-tool", otherTool);
  Json edited = results("ben");
  edited["study_sha256"] = std::string(64, '0');
  writeJson("edited-study", edited);
  Json editedFiles = results("ben");  // as a run on a changed take would record it
  editedFiles["study_files_sha256"] = std::string(64, '1');
  writeJson("edited-files", editedFiles);
  Json unhashed = results("ben");  // as a tool that records no hash (the desktop tool) saves
  unhashed.erase("study_sha256");
  writeJson("unhashed", unhashed);
  Json studyLevel = results("ben");
  studyLevel["consensus"] = Json::object();
  writeJson("study-level", studyLevel);
  const Case cases[] = {
      {at("ada") + " " + at("ada-seed4"),
       at("ada-seed4") + "/results.json: parameters.seed: is 4 but 1"},
      {at("ada") + " " + at("ben") + " " + at("ada"), "actor 'Ada' is also in " + at("ada")},
      {at("ada") + " " + at("other-tool"),
       "tool: is 'markerlab 0.0.9' but 'markerlab 0.1.0' in " + at("ada") + "/results.json"},
      {at("ada") + " " + at("edited-study"), "study_sha256: is '0000"},
      {at("ada") + " " + at("unhashed"), "study_sha256: is absent but '"},
      {at("ada") + " " + at("edited-files"),
       "study_files_sha256: is '1111111111111111111111111111111111111111111111111111111111111111' "
       "but '"},
      {at("ada") + " " + at("study-level"), "consensus: a study-level field"},
      {at("ada") + " " + at("ben"), "the parts hold 2 of the 3 actors of " + study_.string() +
                                        "; missing: Cleo (analyse them, or pass --allow-missing"},
      {at("ada") + " " + at("nowhere"), at("nowhere") + ": no such file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.parts);
    const CliRun r = merge(at("merged") + " " + c.parts);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_TRUE(contains(r.output, c.message)) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "merged" / "results.json"));
  }
  // With --allow-missing the actors there are, and a warning naming the rest.
  const CliRun partial = merge(at("merged") + " --allow-missing " + at("ben") + " " + at("ada"));
  ASSERT_EQ(partial.status, 0) << partial.output;
  EXPECT_TRUE(contains(partial.output, "not merged (no part holds them): Cleo")) << partial.output;
  const Json merged = results("merged");
  ASSERT_EQ(merged["actors"].size(), 2u);
  EXPECT_EQ(merged["actors"][0]["name"], "Ada");
  // An existing merge is kept without --force, as analyze keeps its results.
  const std::string before = slurp(dir_ / "merged" / "results.json");
  const CliRun again = merge(at("merged") + " --allow-missing " + at("ada"));
  EXPECT_EQ(again.status, 1);
  EXPECT_TRUE(contains(again.output, "exists already")) << again.output;
  EXPECT_EQ(slurp(dir_ / "merged" / "results.json"), before);
  ASSERT_EQ(merge(at("merged") + " --allow-missing --force " + at("ada")).status, 0);
  EXPECT_EQ(results("merged")["actors"].size(), 1u);
  EXPECT_EQ(merge(at("merged")).status, 1);  // no part
}

TEST_F(Cluster, AnActorTheStudyDoesNotHaveIsNamedWithTheStudyAndItsActors) {
  const CliRun r = runCli("analyze " + study_.string() + " --out " + at("out") +
                          " --quiet --actor Ada --actor Zoe");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(contains(r.output, study_.string() +
                                     ": actors: has no actor 'Zoe' (its actors: Ada, Ben, Cleo)"))
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "results.json"));
}

// The headless commands map no Qt or VTK library: markerlab-cli does not link them (ldd lists
// every library the loader maps for it, and it opens none itself); markerlab-figures, which
// draws --figures, does, so the check would see them.
TEST(HeadlessCli, LinksNoQtOrVtkLibrary) {
  const std::string cli = commandOutput("ldd " MARKERLAB_CLI " 2>&1");
  ASSERT_TRUE(contains(cli, "libc.so")) << cli;  // ldd ran and listed the libraries
  EXPECT_FALSE(contains(cli, "libQt")) << cli;
  EXPECT_FALSE(contains(cli, "libvtk")) << cli;
#ifdef MARKERLAB_FIGURES
  const std::string figures = commandOutput("ldd " MARKERLAB_FIGURES " 2>&1");
  EXPECT_TRUE(contains(figures, "libQt6")) << figures;
  EXPECT_TRUE(contains(figures, "libvtk")) << figures;
#endif
}

// merge --figures without a display is refused before anything is written.
TEST_F(Cluster, MergeFiguresWithoutADisplayAreRefusedBeforeTheMerge) {
  if (!MARKERLAB_CLI_HAS_GUI) GTEST_SKIP() << "markerlab-cli built without the GUI: no --figures";
  analyze("ada", kCheap + " --actor Ada");
  const CliRun r =
      runCli("merge " + at("merged") + " --figures --allow-missing " + at("ada"), "env -u DISPLAY");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "--figures: the head figure is rendered with OpenGL")) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "merged" / "results.json"));
}

// bench: the machine with the table, and the analysis's peak memory.
TEST(Bench, PrintsTheMachineAndThePeakMemory) {
  const CliRun r = runCli("bench --restarts 2 --k-max 3 --threads 1 --selectors pfa --folds 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto machine = r.output.find("machine: cpu ");
  ASSERT_NE(machine, std::string::npos) << r.output;
  const std::string line = r.output.substr(machine, r.output.find('\n', machine) - machine);
  EXPECT_TRUE(contains(line, ", simd ")) << line;
  EXPECT_TRUE(contains(line, ", 1 threads of ")) << line;
  EXPECT_LT(machine, r.output.find("actor        total s")) << "the machine comes before the table";
  double loaded = 0, analysed = 0;
  const auto at = r.output.find("peak memory: ");
  ASSERT_NE(at, std::string::npos) << r.output;
  ASSERT_EQ(std::sscanf(r.output.c_str() + at,
                        "peak memory: %lf MiB resident after loading the study, %lf MiB", &loaded,
                        &analysed),
            2)
      << r.output.substr(at);
  EXPECT_GT(loaded, 1.0);  // a process holds at least its libraries
  EXPECT_GE(analysed, loaded);
}
