// Every kind of inconsistency in a layout or study file gives a FileError naming the file,
// the field and the culprit (issue 4, "Bad input").
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/file_error.h"
#include "io/layout_io.h"
#include "io/study_io.h"
#include "temp_folder.h"

using namespace markerlab;
namespace fs = std::filesystem;

namespace {

class Faults : public test::TempFolderTest {
 protected:
  template <typename Read>
  std::string errorOf(const fs::path& path, Read read) {
    try {
      read(path);
    } catch (const FileError& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("not a FileError: ") + e.what();
    }
    return "no error";
  }
};

struct Case {
  std::string markers;  // the JSON of the markers array
  std::string message;  // after "<file>: "
};

const char* kHeads =
    R"({"name": "H1", "role": "head"}, {"name": "H2", "role": "head"}, {"name": "H3", "role": "head"})";

}  // namespace

TEST_F(Faults, EveryLayoutInconsistencyNamesTheCulprit) {
  const std::string h = kHeads;
  const std::vector<Case> cases = {
      {h + R"(, {"name": "H1", "role": "face"})", "marker name 'H1' appears twice"},
      {h + R"(, {"name": "A", "role": "face", "mirror": "B"})",
       "marker 'A' names mirror 'B', which is not in the layout"},
      {h + R"(, {"name": "A", "role": "face", "mirror": "B"}, {"name": "B", "role": "face"})",
       "mirror pair is not reciprocal: 'A' names 'B', but 'B' names no mirror"},
      {h + R"(, {"name": "A", "role": "face", "mirror": "A"})", "marker 'A' names itself as mirror"},
      {h + R"(, {"name": "A", "role": "face", "mirror": "H1"}, {"name": "H1x", "role": "face"})",
       "mirror pair is not reciprocal: 'A' names 'H1', but 'H1' names no mirror"},
      {R"({"name": "H1", "role": "head", "mirror": "A"}, {"name": "A", "role": "face", "mirror": "H1"})",
       "mirror pair 'H1'/'A' mixes a head and a face marker"},
      {h, "the layout has no face markers"},
      {"", "the layout has no markers"},
      {h + R"(, {"name": "", "role": "face"})", "marker 3 has an empty name"},
      {h + R"(, {"name": "A", "role": "face", "vertex": -4})",
       "markers[3] ('A').vertex: expected a vertex index >= 0, found -4"},
      {h + R"(, {"name": "A", "role": "face", "vertex": 1.5})", "markers[3].vertex"},
      {h + R"(, {"name": "A", "role": "face", "mirror": 3})", "markers[3].mirror: expected a string"},
      {h + R"(, {"name": "A"})", "markers[3].role"},
      {h + R"(, {"role": "face"})", "markers[3].name"},
      {h + R"(, "A")", "markers[3]: expected an object"},
  };
  for (const Case& c : cases) {
    const fs::path p =
        write("l.layout.json", R"({"format": "markerlab-layout", "version": 1, "markers": [)" +
                                   c.markers + "]}");
    const std::string e = errorOf(p, readLayout);
    EXPECT_NE(e.find(p.string() + ": "), std::string::npos) << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.markers << "\n -> " << e;
  }
}

TEST_F(Faults, LayoutFileStructure) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "the file is empty (expected a JSON object)"},
      {R"({"format": "markerlab-layout", "version": 1, "markers": [)",
       "line 1 column 58: malformed JSON: syntax error while parsing value - unexpected end of "
       "input"},
      // A number beyond double's range is refused where it stands (found by fuzz_json).
      {"{\"format\": \"markerlab-layout\", \"version\": 1,\n \"markers\": [1E400]}",
       "line 2 column 14: malformed JSON: number overflow parsing '1E400' (beyond the range of a "
       "number)"},
      {R"({"format": "markerlab-layout", "version": 1, "markers": {}})",
       "markers: expected an array, found an object"},
      {R"({"format": "markerlab-layout", "version": 1})", "markers"},
      {R"({"format": "markerlab-study", "version": 1, "markers": []})",
       "format: expected \"markerlab-layout\""},
      {R"([1, 2])", "expected"},
  };
  for (const auto& [text, message] : cases) {
    const fs::path p = write("s.layout.json", text);
    const std::string e = errorOf(p, readLayout);
    EXPECT_NE(e.find(p.string() + ": "), std::string::npos) << e;
    EXPECT_NE(e.find(message), std::string::npos) << text << "\n -> " << e;
  }
}

TEST_F(Faults, StudyInconsistenciesNameTheFieldAndTheCulprit) {
  write("a.layout.json", std::string(R"({"format": "markerlab-layout", "version": 1, "markers": [)") +
                             kHeads + R"(, {"name": "Chin", "role": "face"}]})");
  write("t.csv", "frame,H1_X,H1_Y,H1_Z,H2_X,H2_Y,H2_Z,H3_X,H3_Y,H3_Z\n0,0,0,0,1,0,0,0,1,0\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"name": "A", "layout": "a.layout.json", "takes": ["t.csv"]})", "Chin"},
      {R"({"name": "A", "layout": "a.layout.json", "takes": []})",
       "actors[0] ('A').takes: expected a non-empty array of take paths"},
      {R"({"name": "A", "layout": "a.layout.json", "takes": [3]})",
       "actors[0] ('A').takes[0]: expected a path string"},
      {R"({"name": "A", "layout": "a.layout.json", "takes": ["none.c3d"]})",
       "actors[0] ('A').takes[0]: names "},
      {R"({"name": "A", "layout": "missing.layout.json", "takes": ["t.csv"]})",
       "actors[0] ('A').layout: names "},
      {R"({"name": "A", "layout": "a.layout.json", "takes": ["t.csv"], "scans": {"neutral": "n.obj", "shapes": {}}})",
       "has scans but no basis (a plain capture has neither)"},
      {R"({"name": "A", "layout": "a.layout.json", "takes": ["t.csv"], "basis": {"take": "t.csv", "neutral_frame": 0, "frames": {"x": 0}}})",
       "has a basis but no scans (a plain capture has neither)"},
      {R"({"layout": "a.layout.json", "takes": ["t.csv"]})", "actors[0].name"},
  };
  for (const auto& [actor, message] : cases) {
    const fs::path p = write("s.study.json", R"({"format": "markerlab-study", "version": 1, "actors": [)" +
                                                 actor + "]}");
    const std::string e = errorOf(p, [](const fs::path& q) { readStudy(q); });
    EXPECT_NE(e.find(".json: "), std::string::npos) << e;
    EXPECT_NE(e.find(message), std::string::npos) << actor << "\n -> " << e;
  }
}
