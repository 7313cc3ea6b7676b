// results.json read back: every value the analysis wrote comes back, joined to its study the
// file gives exactly the bytes it was read from, and a damaged or foreign file is refused with
// the field that is wrong.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "demo/demo_study.h"
#include "io/csv_writer.h"
#include "io/file_error.h"
#include "io/results_io.h"
#include "io/study_io.h"
#include "temp_folder.h"

namespace markerlab {
namespace {

namespace fs = std::filesystem;

// Small, as every test of this suite runs it once in its own process (and under the
// sanitizers in CI): what is checked does not depend on the size of the sweep.
AnalysisParameters fewRestarts() {
  AnalysisParameters p;
  p.pfa.restarts = 5;
  p.pfa.kMax = 12;
  p.pfa.seed = 7;
  p.pfa.threads = 2;
  return p;
}

// One analysis of the demo study for the whole suite: it is the expensive part.
const StudyAnalysis& demoAnalysis() {
  static const StudyAnalysis analysis = analyzeStudy(makeDemoStudy(), fewRestarts());
  return analysis;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ResultsIo : public test::TempFolderTest {
 protected:
  // Writes the demo results, lets `damage` edit the JSON, writes it back; returns the path.
  fs::path damaged(const std::function<void(nlohmann::ordered_json&)>& damage) {
    auto j =
        nlohmann::ordered_json::parse(resultsToJson(demoAnalysis(), "test", kBuiltinDemoStudy));
    damage(j);
    return write("results.json", j.dump(2));
  }
  std::string readError(const fs::path& p) {
    try {
      readResults(p);
    } catch (const FileError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST_F(ResultsIo, ReadsBackEveryValueWritten) {
  const StudyAnalysis& a = demoAnalysis();
  writeResults(dir_, a, "markerlab test", false, kBuiltinDemoStudy);
  const ResultsFile r = readResults(dir_ / "results.json");
  EXPECT_EQ(r.tool, "markerlab test");
  EXPECT_EQ(r.study, kBuiltinDemoStudy);
  EXPECT_EQ(r.analysis.parameters.pfa.restarts, 5);
  EXPECT_EQ(r.analysis.parameters.pfa.kMax, 12);
  EXPECT_EQ(r.analysis.parameters.pfa.seed, 7u);
  EXPECT_EQ(r.analysis.parameters.variance, 0.98);
  EXPECT_EQ(r.analysis.parameters.solver, SolverMode::Bounded);
  ASSERT_EQ(r.analysis.actors.size(), a.actors.size());
  for (std::size_t i = 0; i < a.actors.size(); ++i) {
    const ActorAnalysis &want = a.actors[i], &got = r.analysis.actors[i];
    SCOPED_TRACE(want.name);
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.faceMarkerNames, want.faceMarkerNames);
    EXPECT_EQ(got.headMarkerNames, want.headMarkerNames);
    EXPECT_EQ(got.q, want.q);
    EXPECT_EQ(got.explainedVariance, want.explainedVariance);
    EXPECT_EQ(got.best, want.best);
    ASSERT_EQ(got.sweep.size(), want.sweep.size());
    for (std::size_t s = 0; s < want.sweep.size(); ++s) {
      EXPECT_EQ(got.sweep[s].k, want.sweep[s].k);
      EXPECT_EQ(got.sweep[s].faceMarkers, want.sweep[s].faceMarkers);
      EXPECT_EQ(got.sweep[s].frequency, want.sweep[s].frequency);  // exact: shortest round trip
      EXPECT_EQ(got.sweep[s].error, want.sweep[s].error);
      EXPECT_EQ(got.sweep[s].stableRestart, want.sweep[s].stableRestart);
    }
  }
}

TEST_F(ResultsIo, JoinedToItsStudyGivesTheSameFileAgain) {
  // The file holds the sweep; the study gives back the basis, the complete set's weights and
  // the take summaries. Together they must be the analysis that wrote the file, to the byte.
  const std::string original = resultsToJson(demoAnalysis(), "t", kBuiltinDemoStudy);
  const fs::path p = write("results.json", original);
  const ResultsFile r = readResults(p);
  const StudyAnalysis joined = resultsForStudy(r, p, makeDemoStudy());
  EXPECT_EQ(resultsToJson(joined, "t", kBuiltinDemoStudy), original);
  ASSERT_EQ(joined.actors.size(), 3u);
  for (std::size_t i = 0; i < joined.actors.size(); ++i) {
    const ActorAnalysis &want = demoAnalysis().actors[i], &got = joined.actors[i];
    ASSERT_TRUE(got.basis.has_value());
    EXPECT_EQ(got.faceMarkerLayoutIndex, want.faceMarkerLayoutIndex);
    ASSERT_EQ(got.referenceWeights.size(), want.referenceWeights.size());
    for (std::size_t t = 0; t < want.referenceWeights.size(); ++t) {
      const Eigen::ArrayXXd g = got.referenceWeights[t].array(),
                            w = want.referenceWeights[t].array();
      EXPECT_TRUE(((g == w) || (g.isNaN() && w.isNaN())).all()) << "take " << t;
    }
  }
}

// The demo's analysis with what analyze --compare and --consensus add, made by hand (the
// selectors themselves are tested in core): the files must carry it, not recompute it.
StudyAnalysis withComparedAndConsensus() {
  StudyAnalysis a = demoAnalysis();
  a.parameters.consensus = true;
  for (ActorAnalysis& actor : a.actors) {
    std::vector<SelectedSet> common;
    for (const SweepPoint& p : actor.sweep) {
      SelectedSet s;
      s.faceMarkers = p.faceMarkers;
      s.error = p.error * 1.25;
      s.errorHeldout = p.error * 1.5;
      s.shapeRmse.assign(actor.basis->shapeNames.size(), 0.125);
      common.push_back(std::move(s));
    }
    actor.selections.emplace_back("consensus", std::move(common));
    ComparedLayout lab;
    lab.source = "lab, 2025.layout.json";
    lab.set.faceMarkers = {0, 1, 2, 5};
    lab.set.error = 0.03125;
    lab.set.errorHeldout = 0.0625;
    lab.set.shapeRmse.assign(actor.basis->shapeNames.size(), 0.25);
    lab.randomPercentile = 12.5;
    lab.randomDraws = 40;
    actor.compared.push_back(lab);
  }
  return a;
}

TEST_F(ResultsIo, ComparedLayoutsAndTheConsensusComeBackAndGiveTheSameFile) {
  const StudyAnalysis analysis = withComparedAndConsensus();
  const std::string original = resultsToJson(analysis, "t", kBuiltinDemoStudy);
  const fs::path p = write("results.json", original);
  const ResultsFile r = readResults(p);
  EXPECT_TRUE(r.analysis.parameters.consensus);
  for (std::size_t i = 0; i < analysis.actors.size(); ++i) {
    const ActorAnalysis& got = r.analysis.actors[i];
    ASSERT_EQ(got.compared.size(), 1u);
    EXPECT_EQ(got.compared[0].source, "lab, 2025.layout.json");
    EXPECT_EQ(got.compared[0].set.faceMarkers, (std::vector<int>{0, 1, 2, 5}));
    EXPECT_EQ(got.compared[0].set.error, 0.03125);
    EXPECT_EQ(got.compared[0].set.errorHeldout, 0.0625);
    EXPECT_EQ(got.compared[0].randomPercentile, 12.5);
    EXPECT_EQ(got.compared[0].randomDraws, 40);
    ASSERT_NE(got.selection("consensus"), nullptr);
    EXPECT_EQ(got.selection("consensus")->size(), analysis.actors[i].sweep.size());
  }
  // The study-level view: per count the markers and every actor's error.
  const auto j = nlohmann::json::parse(original);
  ASSERT_TRUE(j.contains("consensus"));
  const auto& first = j["consensus"]["markers_by_count"][0];
  EXPECT_EQ(first["count"], analysis.actors[0].sweep[0].faceMarkers.size());
  for (const ActorAnalysis& actor : analysis.actors) {
    EXPECT_EQ(first["mse"][actor.name].get<double>(), actor.sweep[0].error * 1.25);
    EXPECT_EQ(first["mse_heldout"][actor.name].get<double>(), actor.sweep[0].error * 1.5);
  }
  const StudyAnalysis joined = resultsForStudy(r, p, makeDemoStudy());
  EXPECT_EQ(resultsToJson(joined, "t", kBuiltinDemoStudy), original);
  // curve.csv: a row per compared layout, its file named in a quoted field (it has a comma).
  const std::string csv = curveToCsv(analysis);
  const std::string row = analysis.actors[0].name + ",,4,0.03125,,\"compared:lab, 2025.layout.json\",0.0625\n";
  EXPECT_NE(csv.find(row), std::string::npos) << csv.substr(0, 400);
}

TEST_F(ResultsIo, TheCurveToReadHasSixDigitsWhereCurveCsvHasEveryBit) {
  const std::string full = curveToCsv(demoAnalysis());
  const std::string toRead = curveToCsvToRead(demoAnalysis());
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream in(line);
    for (std::string f; std::getline(in, f, ',');) out.push_back(f);
    return out;
  };
  const std::vector<std::string> a = lines(full), b = lines(toRead);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a[0], b[0]);
  int shortened = 0;
  for (std::size_t i = 1; i < a.size(); ++i) {
    const std::vector<std::string> x = fields(a[i]), y = fields(b[i]);
    ASSERT_EQ(x.size(), y.size()) << a[i];
    for (std::size_t f = 0; f < x.size(); ++f) {
      if (f != 3 || x[f].empty()) {
        EXPECT_EQ(x[f], y[f]) << a[i];
        continue;
      }
      // The MSE column: the same value, rounded to 6 significant digits.
      const double v = std::stod(x[f]);
      EXPECT_EQ(y[f], csvNumber(v)) << a[i];
      EXPECT_NEAR(std::stod(y[f]), v, 5e-6 * std::abs(v)) << a[i];
      shortened += y[f].size() < x[f].size();
    }
  }
  EXPECT_GT(shortened, 0);
}

TEST_F(ResultsIo, NamesTheStudyRelativeToTheResultsFolder) {
  const fs::path study = writeStudyFiles(makeDemoStudy(), dir_ / "study", "demo");
  writeResults(dir_ / "out", demoAnalysis(), "t", false, study.string());
  const auto j = nlohmann::json::parse(slurp(dir_ / "out" / "results.json"));
  EXPECT_EQ(j["study"], "../study/demo.study.json");
  const ResultsFile r = readResults(dir_ / "out" / "results.json");
  EXPECT_TRUE(fs::equivalent(r.study, study)) << r.study;
  // The study read from there joins the results as well as the built-in one does.
  const StudyAnalysis joined =
      resultsForStudy(r, dir_ / "out" / "results.json", readStudy(r.study));
  EXPECT_EQ(joined.actors.size(), 3u);
}

TEST_F(ResultsIo, DamagedFilesNameTheField) {
  EXPECT_NE(readError(damaged([](auto& j) { j["format"] = "markerlab-study"; })).find("format"),
            std::string::npos);
  const std::string marker = readError(
      damaged([](auto& j) { j["actors"][0]["sweep"][0]["markers"][0] = "NoSuchMarker"; }));
  EXPECT_NE(marker.find("actors[0].sweep[0].markers"), std::string::npos) << marker;
  EXPECT_NE(marker.find("'NoSuchMarker' is not one of the actor's face markers"),
            std::string::npos);
  const std::string best = readError(damaged([](auto& j) { j["actors"][1]["best"]["k"] = 999; }));
  EXPECT_NE(best.find("actors[1].best.k: k = 999 is not in the sweep"), std::string::npos) << best;
  const std::string freq = readError(damaged([](auto& j) {
    auto& f = j["actors"][0]["sweep"][2]["frequencies"];
    f[f.begin().key()] = 1.5;
  }));
  EXPECT_NE(freq.find("actors[0].sweep[2].frequencies."), std::string::npos) << freq;
  EXPECT_NE(freq.find("expected a fraction in 0..1"), std::string::npos) << freq;
  const std::string seed = readError(damaged([](auto& j) { j["parameters"]["seed"] = "one"; }));
  EXPECT_NE(seed.find("parameters.seed: expected an integer, found a string"), std::string::npos)
      << seed;
  const std::string solver =
      readError(damaged([](auto& j) { j["parameters"]["solver"] = "magic"; }));
  EXPECT_NE(solver.find("parameters"), std::string::npos) << solver;
  EXPECT_NE(solver.find("magic"), std::string::npos) << solver;
  const std::string names =
      readError(damaged([](auto& j) { j["actors"][2].erase("face_marker_names"); }));
  EXPECT_NE(names.find("actors[2].face_marker_names: missing field"), std::string::npos) << names;
  EXPECT_NE(readError(write("empty.json", "")).find("empty"), std::string::npos);
}

TEST_F(ResultsIo, ResultsOfAnotherStudyAreRefused) {
  const fs::path p = write("results.json", resultsToJson(demoAnalysis(), "t"));
  const ResultsFile r = readResults(p);
  EXPECT_TRUE(r.study.empty());
  Study other = makeDemoStudy();
  other.actors[1].name = "Zoe";
  try {
    resultsForStudy(r, p, other);
    FAIL() << "expected an error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("actor 'Ben': the study has no actor of that name"),
              std::string::npos)
        << e.what();
  }
  Study fewer = makeDemoStudy();
  fewer.actors[0].layout.markers.pop_back();
  try {
    resultsForStudy(r, p, fewer);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Ada"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace markerlab
