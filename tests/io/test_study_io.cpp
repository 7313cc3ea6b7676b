// Study and layout files: every inconsistency is an error naming the file and the culprit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/study/analysis.h"
#include "demo/demo_study.h"
#include "io/file_error.h"
#include "io/layout_io.h"
#include "io/results_io.h"
#include "io/scan_io.h"
#include "io/study_io.h"
#include "same_bits.h"
#include "temp_folder.h"

using namespace markerlab;
namespace fs = std::filesystem;

namespace {

// A tiny but complete study on disk: 3 head + 3 face markers, a 4-vertex scan with two
// shapes, a 10-frame basis take and a 10-frame performance, all as plain text files.
class StudyFiles : public test::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    write("a.layout.json", R"({"format": "markerlab-layout", "version": 1, "markers": [
      {"name": "H1", "role": "head"}, {"name": "H2", "role": "head"}, {"name": "H3", "role": "head"},
      {"name": "F_L", "role": "face", "mirror": "F_R", "vertex": 0},
      {"name": "F_R", "role": "face", "mirror": "F_L", "vertex": 1},
      {"name": "Chin", "role": "face", "vertex": 2}]})");
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n";
    write("neutral.obj", obj);
    write("open.obj", obj);
    write("smile.obj", obj);
    std::string csv = "frame";
    for (const char* m : {"H1", "H2", "H3", "F_L", "F_R", "Chin"})
      for (const char* a : {"_X", "_Y", "_Z"}) csv += std::string(",") + m + a;
    csv += "\n";
    const double head[3][3] = {{0, 100, 0}, {80, 50, 0}, {-80, 50, 0}};
    for (int f = 0; f < 10; ++f) {
      csv += std::to_string(f);
      for (const auto& h : head)
        for (double v : h) csv += ',' + std::to_string(v);
      for (int m = 0; m < 3; ++m)
        for (int a = 0; a < 3; ++a) csv += ',' + std::to_string(10.0 * m + a + 0.5 * f * (m == a));
      csv += "\n";
    }
    write("calibration.csv", csv);
    write("performance.csv", csv);
  }
  fs::path study(const std::string& basisFrames = R"("open": 3, "smile": 7)",
                 const std::string& shapes = R"("open": "open.obj", "smile": "smile.obj")") {
    return write("s.study.json", R"({"format": "markerlab-study", "version": 1, "actors": [
      {"name": "A", "layout": "a.layout.json",
       "scans": {"neutral": "neutral.obj", "shapes": {)" +
                                     shapes + R"(}},
       "basis": {"take": "calibration.csv", "neutral_frame": 0, "frames": {)" +
                                     basisFrames + R"(}},
       "takes": ["performance.csv"]}]})");
  }
  // The message of the FileError the study throws (empty if none).
  std::string errorOf(const fs::path& path) {
    try {
      readStudy(path);
    } catch (const FileError& e) {
      return e.what();
    }
    return "";
  }
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_F(StudyFiles, AValidStudyLoadsWithShapesInTheBasisOrder) {
  const Study s = readStudy(study(R"("smile": 7, "open": 3)"));
  ASSERT_EQ(s.actors.size(), 1u);
  const Actor& a = s.actors[0];
  ASSERT_TRUE(a.scans && a.basis && a.basisTake);
  EXPECT_EQ(a.scans->shapeNames, (std::vector<std::string>{"smile", "open"}));
  EXPECT_EQ(a.scans->vertexCount(), 4);
  EXPECT_EQ(a.scans->triangles.rows(), 2);
  EXPECT_EQ(a.basis->shapeFrames.at(0), (std::pair<std::string, int>{"smile", 7}));
  EXPECT_EQ(a.takes.at(0).frameCount(), 10);
}

TEST_F(StudyFiles, BasisFrameOutsideItsTake) {
  const std::string e = errorOf(study(R"("open": 3, "smile": 12)"));
  EXPECT_TRUE(contains(e, "s.study.json")) << e;
  EXPECT_TRUE(contains(e, "basis frame 12 of 'smile' is outside basis take")) << e;
  EXPECT_TRUE(contains(e, "frames 0..9")) << e;
}

TEST_F(StudyFiles, BasisShapeWithoutScanAndScanWithoutBasisFrame) {
  std::string e = errorOf(study(R"("open": 3, "smile": 7, "frown": 5)"));
  EXPECT_TRUE(contains(e, "basis shape 'frown' has no scan")) << e;
  e = errorOf(study(R"("open": 3)"));
  EXPECT_TRUE(contains(e, "scan 'smile' has no basis frame")) << e;
}

TEST_F(StudyFiles, ScanWithAnotherVertexCount) {
  write("smile.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string e = errorOf(study());
  EXPECT_TRUE(contains(e, "scan of 'smile' has 3 vertices, the neutral 4")) << e;
}

TEST_F(StudyFiles, LayoutVertexOutsideTheScan) {
  write("a.layout.json", R"({"format": "markerlab-layout", "version": 1, "markers": [
      {"name": "H1", "role": "head"}, {"name": "H2", "role": "head"}, {"name": "H3", "role": "head"},
      {"name": "F_L", "role": "face", "mirror": "F_R", "vertex": 0},
      {"name": "F_R", "role": "face", "mirror": "F_L", "vertex": 9},
      {"name": "Chin", "role": "face", "vertex": 2}]})");
  const std::string e = errorOf(study());
  EXPECT_TRUE(contains(e, "marker 'F_R' sits on vertex 9, but the neutral scan has 4 vertices"))
      << e;
}

TEST_F(StudyFiles, MissingReferencedFileNamesTheStudyFieldAndTheFile) {
  fs::remove(dir_ / "smile.obj");
  const std::string e = errorOf(study());
  EXPECT_TRUE(contains(e, "s.study.json")) << e;
  EXPECT_TRUE(contains(e, "scans.shapes.smile")) << e;
  EXPECT_TRUE(contains(e, "smile.obj, which does not exist")) << e;
}

TEST_F(StudyFiles, WrongFieldTypesAndFormat) {
  std::string e = errorOf(write("t.study.json", R"({"format": "markerlab-study", "version": 1,
    "actors": [{"name": "A", "layout": 7, "takes": []}]})"));
  EXPECT_TRUE(contains(e, "actors[0].layout: expected a string, found an integer")) << e;
  e = errorOf(write("u.study.json", R"({"format": "markerlab-layout", "version": 1})"));
  EXPECT_TRUE(contains(e, "format: expected \"markerlab-study\"")) << e;
  e = errorOf(
      write("v.study.json", R"({"format": "markerlab-study", "version": 2, "actors": []})"));
  EXPECT_TRUE(contains(e, "version 2 is not supported")) << e;
}

TEST_F(StudyFiles, LayoutFaultsNameTheLayoutFileAndTheMarker) {
  const fs::path bad = write("b.layout.json", R"({"format": "markerlab-layout", "version": 1,
    "markers": [{"name": "X", "role": "eye"}]})");
  try {
    readLayout(bad);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_TRUE(contains(e.what(),
                         "b.layout.json: markers[0] ('X').role: expected \"head\" or "
                         "\"face\", found \"eye\""))
        << e.what();
  }
}

namespace {

// An actor's "scans" field; shared by all three actors with the defaults.
std::string scans(const std::string& neutral = "neutral.obj",
                  const std::string& open = R"("open.obj")",
                  const std::string& smile = "smile.obj") {
  return R"("scans": {"neutral": ")" + neutral + R"(", "shapes": {"open": )" + open +
         R"(, "smile": ")" + smile + R"("}})";
}
const std::string kScans = scans();

// Three actors naming the same scans, takes and truth (the virtual study shares its
// ICT-FaceKit scans so): each file is read once and every actor gets the same data as a
// study of its own would, on any thread count.
class SharedStudyFiles : public StudyFiles {
 protected:
  // Actors A, B, C (the last two as given), or A alone.
  fs::path sharedStudy(const std::string& actorB = kScans, const std::string& actorC = kScans,
                       bool onlyA = false) {
    const std::string rest = R"(, "layout": "a.layout.json",
       "basis": {"take": "calibration.csv", "neutral_frame": 0, "frames": {"open": 3, "smile": 7}},
       "takes": ["performance.csv"], "truth": {"performance.csv": "performance.weights.csv"}})";
    std::string text = R"({"format": "markerlab-study", "version": 1, "actors": [)";
    text += R"({"name": "A", )" + kScans + rest;
    if (!onlyA) {
      text += R"(, {"name": "B", )" + actorB + rest;
      text += R"(, {"name": "C", )" + actorC + rest;
    }
    return write(onlyA ? "alone.study.json" : "shared.study.json", text + "]}");
  }
  void SetUp() override {
    StudyFiles::SetUp();
    write("smile.obj", "v 0 0 0\nv 1 0.5 0\nv 0 1 0.25\nv 0 0 1\nf 1 2 3\nf 1 3 4\n");
    std::string weights = "frame,open,smile\n";
    for (int f = 0; f < 10; ++f)
      weights += std::to_string(f) + ",0.1,0." + std::to_string(f) + "\n";
    write("performance.weights.csv", weights);
  }
  std::string errorOf(const fs::path& path, int threads) {
    try {
      readStudy(path, nullptr, threads);
    } catch (const FileError& e) {
      return e.what();
    }
    return "";
  }
};

using test::sameBits;

void expectSameActor(const Actor& x, const Actor& y) {
  ASSERT_TRUE(x.scans && y.scans && x.basisTake && y.basisTake);
  EXPECT_TRUE(sameBits(x.scans->neutral, y.scans->neutral));
  EXPECT_TRUE(sameBits(x.scans->triangles, y.scans->triangles));
  EXPECT_EQ(x.scans->shapeNames, y.scans->shapeNames);
  ASSERT_EQ(x.scans->shapes.size(), y.scans->shapes.size());
  for (std::size_t s = 0; s < x.scans->shapes.size(); ++s)
    EXPECT_TRUE(sameBits(x.scans->shapes[s], y.scans->shapes[s])) << s;
  EXPECT_EQ(x.scans->neutralSource, y.scans->neutralSource);
  EXPECT_TRUE(sameBits(x.basisTake->positionsMm, y.basisTake->positionsMm));
  ASSERT_EQ(x.takes.size(), y.takes.size());
  for (std::size_t t = 0; t < x.takes.size(); ++t) {
    EXPECT_TRUE(sameBits(x.takes[t].positionsMm, y.takes[t].positionsMm));
    EXPECT_EQ(x.takes[t].markerNames, y.takes[t].markerNames);
    EXPECT_EQ(x.takes[t].source, y.takes[t].source);
  }
  ASSERT_EQ(x.truth.size(), y.truth.size());
  for (std::size_t t = 0; t < x.truth.size(); ++t) {
    ASSERT_EQ(x.truth[t].has_value(), y.truth[t].has_value());
    if (x.truth[t]) {
      EXPECT_TRUE(sameBits(x.truth[t]->values, y.truth[t]->values));
    }
  }
}

}  // namespace

TEST_F(SharedStudyFiles, ActorsSharingFilesGetTheSameDataOnAnyThreadCount) {
  const Study alone = readStudy(sharedStudy(kScans, kScans, true), nullptr, 1);
  const ScanMesh smile = readScan(dir_ / "smile.obj");
  for (int threads : {1, 2, 3, 8}) {
    const Study s = readStudy(sharedStudy(), nullptr, threads);
    ASSERT_EQ(s.actors.size(), 3u);
    for (const Actor& a : s.actors) {
      expectSameActor(a, alone.actors.at(0));
      ASSERT_TRUE(a.truth.at(0).has_value());
      EXPECT_EQ(a.truth[0]->frames.size(), 10u);
      EXPECT_TRUE(sameBits(a.scans->shapes.at(1), smile.vertices));
    }
  }
  // A file that is one actor's shape and another's neutral keeps its triangles for the latter.
  write("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 4\nf 2 3 4\nf 1 3 4\n");
  const ScanMesh open = readScan(dir_ / "open.obj");
  const Study s = readStudy(sharedStudy(kScans, scans("open.obj")), nullptr, 2);
  EXPECT_TRUE(sameBits(s.actors.at(2).scans->triangles, open.triangles));
  EXPECT_TRUE(sameBits(s.actors.at(2).scans->neutral, open.vertices));
  EXPECT_TRUE(sameBits(s.actors.at(0).scans->shapes.at(0), open.vertices));
  EXPECT_EQ(s.actors.at(0).scans->triangles.rows(), 2);
}

TEST_F(SharedStudyFiles, TheFirstFaultInStudyOrderIsReportedOnAnyThreadCount) {
  // B and C both name broken scans, C's read (and failing) first on a second thread perhaps:
  // B's comes first in the study, so B's is the message.
  write("bad_b.obj", "v 0 0 0\nv 1 0 x\n");
  write("bad_c.obj", "v 0 0 0\nf 1 2 3\n");
  const fs::path path =
      sharedStudy(scans("neutral.obj", R"("open.obj")", "bad_b.obj"), scans("bad_c.obj"));
  const std::string expected =
      (dir_ / "bad_b.obj").string() + ": line 2: expected 'v x y z' with finite numbers, found 'x'";
  for (int threads : {1, 2, 3, 8}) EXPECT_EQ(errorOf(path, threads), expected) << threads;

  // A fault in the study itself before the broken file (B's shape path) still wins, even
  // though the file was read (and failed) ahead of the study's checks.
  const fs::path studyFirst = sharedStudy(scans("neutral.obj", "5"), scans("bad_c.obj"));
  const std::string first = errorOf(studyFirst, 1);
  EXPECT_EQ(first, (dir_ / "shared.study.json").string() +
                       ": actors[1] ('B').scans.shapes.open: expected a path string");
  for (int threads : {2, 8}) EXPECT_EQ(errorOf(studyFirst, threads), first) << threads;

  // A broken file two actors share: the message of its first place.
  write("smile.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 9\n");
  const std::string shared = errorOf(sharedStudy(), 1);
  EXPECT_EQ(shared, (dir_ / "smile.obj").string() +
                        ": line 5: vertex index 9 out of range: the file has 4 vertices");
  for (int threads : {2, 8}) EXPECT_EQ(errorOf(sharedStudy(), threads), shared) << threads;

  // A missing file is named by the study's field, as without the reading ahead.
  fs::remove(dir_ / "bad_c.obj");
  write("smile.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
  const fs::path missing = sharedStudy(kScans, scans("bad_c.obj"));
  for (int threads : {1, 2})
    EXPECT_NE(errorOf(missing, threads).find("actors[2] ('C').scans.neutral: names"),
              std::string::npos)
        << errorOf(missing, threads);
}

// `analyze --actor`: the study restricted to some actors reads only their files (a cluster task
// of one actor loads one actor), gives each the data the whole study gives it, and refuses a
// name it does not have, naming the study file and the actors it has.
TEST_F(SharedStudyFiles, SomeActorsReadOnlyTheirFilesInTheStudyOrder) {
  const Study whole = readStudy(sharedStudy(), nullptr, 2);
  // C's neutral scan does not exist: the whole study cannot be read, A and B can.
  const fs::path path = sharedStudy(kScans, scans("gone.obj"));
  EXPECT_NE(errorOf(path, 1).find("actors[2] ('C').scans.neutral: names"), std::string::npos);
  const Study some = readStudy(path, nullptr, 2, {"B", "A"});
  ASSERT_EQ(some.actors.size(), 2u);
  EXPECT_EQ(some.actors[0].name, "A");  // the study's order, not the order asked
  EXPECT_EQ(some.actors[1].name, "B");
  expectSameActor(some.actors[0], whole.actors[0]);
  expectSameActor(some.actors[1], whole.actors[1]);
  try {
    readStudy(path, nullptr, 1, {"A", "Zoe"});
    FAIL() << "no error for an actor the study does not have";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()),
              path.string() + ": actors: has no actor 'Zoe' (its actors: A, B, C)");
  }
  EXPECT_EQ(readStudyActorNames(path), (std::vector<std::string>{"A", "B", "C"}));
}

class StudyRoundTrip : public test::TempFolderTest {};

TEST_F(StudyRoundTrip, TheDemoStudyWrittenAndReadBackIsTheSameStudy) {
  const Study demo = makeDemoStudy();
  const fs::path dir = dir_ / "demo";
  const Study back = readStudy(writeStudyFiles(demo, dir));
  ASSERT_EQ(back.actors.size(), demo.actors.size());
  for (std::size_t a = 0; a < demo.actors.size(); ++a) {
    const Actor &x = demo.actors[a], &y = back.actors[a];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.layout.markers.size(), y.layout.markers.size());
    EXPECT_EQ(x.scans->shapeNames, y.scans->shapeNames);
    // OBJ keeps 6 decimals: 1e-6 mm.
    EXPECT_LT((x.scans->neutral - y.scans->neutral).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_EQ(x.basis->shapeFrames, y.basis->shapeFrames);
    ASSERT_EQ(y.takes.size(), 1u);
    // CSV takes are exact, gaps included (NaN != NaN, so compare the gap pattern and values).
    const auto& p = x.takes[0].positionsMm;
    const auto& q = y.takes[0].positionsMm;
    ASSERT_EQ(p.rows(), q.rows());
    EXPECT_TRUE((p.array().isNaN() == q.array().isNaN()).all());
    EXPECT_TRUE((p.array().isNaN() || p.array() == q.array()).all());
    ASSERT_TRUE(y.truth.at(0).has_value());
    EXPECT_EQ(x.truth[0]->values, y.truth[0]->values);
  }
}

TEST(Results, JsonHasTheFieldsOfTheFormatSpecAndNoNaN) {
  const Study demo = makeDemoStudy();
  AnalysisParameters p;
  p.pfa.restarts = 4;
  p.pfa.kMax = 4;
  StudyAnalysis analysis;
  analysis.parameters = p;
  analysis.actors.push_back(analyzeActor(demo.actors[0], p));
  const auto j = nlohmann::json::parse(resultsToJson(analysis, "markerlab test"));
  EXPECT_EQ(j["format"], "markerlab-results");
  EXPECT_EQ(j["version"], 1);
  for (const char* key : {"restarts", "variance", "seed", "solver", "k_min", "k_max"})
    EXPECT_TRUE(j["parameters"].contains(key)) << key;
  const auto& a = j["actors"][0];
  for (const char* key : {"name", "face_markers", "head_markers", "frames_used", "q",
                          "explained_variance", "truth_rmse", "sweep", "best"})
    EXPECT_TRUE(a.contains(key)) << key;
  EXPECT_EQ(a["face_markers"], demo.actors[0].layout.faceMarkers().size());
  ASSERT_EQ(a["sweep"].size(), 3u);  // k = 2, 3, 4
  const auto& entry = a["sweep"][0];
  EXPECT_EQ(entry["k"], 2);
  EXPECT_TRUE(entry["mse"].is_number());
  EXPECT_EQ(entry["frequencies"].size(), a["face_markers"].get<std::size_t>());
  for (const auto& name : entry["markers"]) EXPECT_TRUE(entry["frequencies"].contains(name));
  EXPECT_EQ(a["best"]["rule"], "knee");
  const std::string csv = curveToCsv(analysis);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "actor,k,markers,mse,reconstruction_mm,selector,mse_heldout");
}

TEST(Results, FramesWithoutHeadMarkersAreSkippedCountedAndReportedPerMarker) {
  // The demo actor's performance loses every head marker in frames 100..139 (the head band
  // slipped out of view): those frames are skipped and counted, not zero-filled, and the gap
  // report of results.json names each head marker with its 40-frame gap.
  Study demo = makeDemoStudy();
  Actor& actor = demo.actors[0];
  AnalysisParameters p;
  p.pfa.restarts = 4;
  p.pfa.kMax = 4;
  const ActorAnalysis before = analyzeActor(actor, p);
  Take& take = actor.takes.at(0);
  std::vector<std::string> headNames;
  for (int h : actor.layout.headMarkers()) {
    headNames.push_back(actor.layout.markers[h].name);
    const auto it = std::find(take.markerNames.begin(), take.markerNames.end(), headNames.back());
    ASSERT_NE(it, take.markerNames.end());
    const int column = 3 * static_cast<int>(it - take.markerNames.begin());
    take.positionsMm.block(100, column, 40, 3).setConstant(std::nan(""));
  }
  ASSERT_GE(headNames.size(), 3u);
  StudyAnalysis analysis;
  analysis.parameters = p;
  analysis.actors.push_back(analyzeActor(actor, p));
  const ActorAnalysis& after = analysis.actors[0];
  ASSERT_EQ(before.takes.at(0).framesSkipped, 0);
  EXPECT_EQ(after.takes.at(0).framesSkipped, 40);
  // The PCA sees 40 stabilised frames fewer, and no weights are solved for them.
  EXPECT_EQ(after.framesUsed + after.framesIncomplete,
            before.framesUsed + before.framesIncomplete - 40);
  for (int f = 100; f < 140; ++f) {
    EXPECT_EQ(after.frameUsed.at(0)[f], 0) << f;
    EXPECT_TRUE(after.referenceWeights.at(0).row(f).array().isNaN().all()) << f;
  }
  EXPECT_EQ(after.frameUsed.at(0)[99], 1);
  EXPECT_EQ(after.frameUsed.at(0)[140], 1);

  const auto j = nlohmann::json::parse(resultsToJson(analysis, "markerlab test"));
  const auto& t = j["actors"][0]["takes"][0];
  EXPECT_EQ(t["frames_skipped"], 40);
  EXPECT_EQ(j["actors"][0]["frames_used"], after.framesUsed);
  for (const std::string& name : headNames) {
    ASSERT_TRUE(t["gaps"].contains(name)) << name;
    EXPECT_EQ(t["gaps"][name]["invalid_frames"], 40) << name;
    EXPECT_EQ(t["gaps"][name]["runs"], 1) << name;
    EXPECT_EQ(t["gaps"][name]["longest_run"], 40) << name;
  }
  // The face markers' own occlusions are reported beside them, as the take has them.
  const auto& gaps = after.takes[0].gaps;
  int faceWithGaps = 0;
  for (int m : actor.layout.faceMarkers())
    if (gaps.at(m).invalidFrames > 0) {
      ++faceWithGaps;
      const auto& g = t["gaps"][actor.layout.markers[m].name];
      EXPECT_EQ(g["invalid_frames"], gaps[m].invalidFrames);
      EXPECT_EQ(g["longest_run"], gaps[m].longestRun);
    }
  EXPECT_GT(faceWithGaps, 0) << "the demo take has face-marker occlusions";
}
