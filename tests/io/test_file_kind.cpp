// Files recognised by their content (io/file_kind.h, io/take_reader.h): takes with the wrong
// extension, files that are no take, and MarkerLab files opened where another kind is expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include "io/c3d_writer.h"
#include "io/csv_take.h"
#include "io/file_error.h"
#include "io/file_kind.h"
#include "io/layout_io.h"
#include "io/results_io.h"
#include "io/study_io.h"
#include "io/take_io.h"
#include "io/take_reader.h"
#include "temp_folder.h"
#include "io/trc_take.h"
#include "same_bits.h"

using namespace markerlab;
namespace fs = std::filesystem;

namespace {

class FileKinds : public markerlab::test::TempFolderTest {
 protected:
  // Three markers, four frames, one gap: small enough to check by eye.
  static Take smallTake() {
    Take t;
    t.rateHz = 50.0;
    t.markerNames = {"Brow_L", "Brow_R", "Nose"};
    t.positionsMm.resize(4, 9);
    for (int f = 0; f < 4; ++f)
      for (int c = 0; c < 9; ++c) t.positionsMm(f, c) = 100.0 * c + 1.5 * f;
    t.positionsMm.block<1, 3>(2, 3).setConstant(std::numeric_limits<double>::quiet_NaN());
    return t;
  }
  // Writes `take` with the writer for `written`, then renames it to `name`.
  fs::path writeAs(const std::string& written, const std::string& name, const Take& take) {
    writeTake(dir_ / written, take);
    fs::rename(dir_ / written, dir_ / name);
    return dir_ / name;
  }
  static std::string errorOf(const std::function<void()>& f) {
    try {
      f();
    } catch (const FileError& e) {
      return e.what();
    }
    ADD_FAILURE() << "expected a FileError";
    return {};
  }
  static bool has(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  }
  static void expectSameTake(const Take& expected, const Take& read) {
    EXPECT_EQ(read.markerNames, expected.markerNames);
    EXPECT_EQ(read.rateHz, expected.rateHz);
    EXPECT_TRUE(markerlab::test::sameBits(read.positionsMm, expected.positionsMm));
  }
};

const char* kLayout = R"({"format": "markerlab-layout", "version": 1, "markers": [
  {"name": "root-1", "role": "head"}]})";
const char* kStudy = R"({"format": "markerlab-study", "version": 1, "actors": []})";
const char* kResults = R"({
  "format": "markerlab-results",
  "version": 1,
  "tool": "markerlab 0.1.0"
})";

TEST_F(FileKinds, TrcNamedTxtIsReadAsTrc) {
  const Take take = smallTake();
  TakeReadInfo info;
  const Take read = readTakeWithInfo(writeAs("t.trc", "capture.txt", take), info);
  EXPECT_EQ(info.format, "TRC");
  EXPECT_TRUE(info.warnings.empty());
  expectSameTake(take, read);
}

TEST_F(FileKinds, CsvNamedDatIsReadAsCsv) {
  const Take take = smallTake();
  TakeReadInfo info;
  const Take read = readTakeWithInfo(writeAs("t.csv", "capture.dat", take), info);
  EXPECT_EQ(info.format, "CSV");
  expectSameTake(take, read);
}

TEST_F(FileKinds, C3dWithAnUnusualExtensionIsReadAsC3d) {
  const Take take = smallTake();
  for (const char* name : {"capture.mocap", "capture", "capture.C3D_backup"}) {
    TakeReadInfo info;
    const Take read = readTakeWithInfo(writeAs("t.c3d", name, take), info);
    EXPECT_EQ(info.format, "C3D") << name;
    ASSERT_TRUE(info.c3d.has_value());
    EXPECT_EQ(info.c3d->processor, "Intel");
    expectSameTake(take, read);  // the writer stores floats; these values are exact in float
  }
}

TEST_F(FileKinds, ContentWinsOverAMisleadingExtensionWithAWarning) {
  const Take take = smallTake();
  TakeReadInfo info;
  const fs::path path = writeAs("t.c3d", "looks_like.csv", take);
  expectSameTake(take, readTakeWithInfo(path, info));
  EXPECT_EQ(info.format, "C3D");
  ASSERT_EQ(info.warnings.size(), 1u);
  EXPECT_TRUE(has(info.warnings[0],
                  "looks_like.csv: read as C3D by its content, although its "
                  "extension says CSV"))
      << info.warnings[0];
}

TEST_F(FileKinds, AFileThatIsNoTakeIsRefusedSayingWhatItLooksLike) {
  const fs::path bvh = write("walk.bvh", "HIERARCHY\nROOT Hips\n{\n");
  std::string e = errorOf([&] { readTake(bvh); });
  EXPECT_TRUE(has(e, "walk.bvh: unsupported take format '.bvh'")) << e;
  EXPECT_TRUE(has(e, "the content is text beginning 'HIERARCHY'")) << e;
  EXPECT_TRUE(has(e, "expected a C3D, TRC or CSV take")) << e;

  e = errorOf([&] { readTake(write("take.dat", kLayout)); });
  EXPECT_TRUE(has(e,
                  "take.dat: unsupported take format '.dat', and the content is a MarkerLab "
                  "layout, not a take"))
      << e;
  e = errorOf([&] { readTake(write("noise.bin", std::string("\x01\x02\x03\x00\xff", 5))); });
  EXPECT_TRUE(has(e, "noise.bin: ")) << e;
  EXPECT_TRUE(has(e, "binary data of no known format")) << e;
  e = errorOf([&] { readTake(write("weights", "frame,smile,blink\n0,0.5,0\n")); });
  EXPECT_TRUE(has(e,
                  "a take file without an extension, and the content is a blendshape "
                  "weights table"))
      << e;
}

TEST_F(FileKinds, AKnownExtensionWithUnrecognisedContentGetsTheReadersOwnMessage) {
  // The extension's reader knows best what is wrong with a damaged file of its format.
  const std::string e = errorOf([&] { readTake(write("broken.trc", "PathFile\n")); });
  EXPECT_TRUE(has(e, "broken.trc: line 1: expected 'PathFileType'")) << e;
}

TEST_F(FileKinds, KindsByContent) {
  const Take take = smallTake();
  fs::create_directories(dir_ / "folder");
  const struct {
    fs::path path;
    FileKind kind;
  } cases[] = {
      {dir_ / "missing.c3d", FileKind::Missing},
      {dir_ / "folder", FileKind::Folder},
      {write("empty.json", ""), FileKind::Empty},
      {writeAs("a.c3d", "a.bin", take), FileKind::C3dTake},
      {writeAs("b.trc", "b.txt", take), FileKind::TrcTake},
      {writeAs("c.csv", "c.txt", take), FileKind::CsvTake},
      {write("d.csv", "\xEF\xBB\xBF# rate_hz=100\nframe,a_X,a_Y,a_Z\n"), FileKind::CsvTake},
      {write("w.csv", "frame,smile\n0,1\n"), FileKind::WeightsCsv},
      {write("s.json", kStudy), FileKind::Study},
      {write("l.txt", kLayout), FileKind::Layout},
      {write("r.json", kResults), FileKind::Results},
      {write("o.json", R"({"name": "x"})"), FileKind::OtherJson},
      {write("m.obj", "# scan\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), FileKind::ObjScan},
      {write("m.ply", "ply\nformat ascii 1.0\n"), FileKind::PlyScan},
      {write("m.off", "OFF\n3 1 0\n"), FileKind::OffScan},
      {write("m.stl", "solid head\n"), FileKind::StlScan},
      {write("n.txt", "SPAM and eggs\n"), FileKind::Text},
  };
  for (const auto& c : cases)
    EXPECT_EQ(fileKindOf(c.path), c.kind) << c.path << ": " << describeFile(c.path);
  // "SPAM": second byte 'P' = 0x50, the C3D key, but no processor byte where it points.
  std::string spam = "SPAM";
  spam.resize(2000, ' ');
  EXPECT_EQ(fileKindOf(write("spam.c3d", spam)), FileKind::Text);
}

TEST_F(FileKinds, ResultsOrLayoutOpenedAsAStudyIsRefusedSayingWhatItIs) {
  std::string e = errorOf([&] { readStudy(write("results.json", kResults)); });
  EXPECT_TRUE(has(e,
                  "results.json: format: expected \"markerlab-study\", found "
                  "\"markerlab-results\": this is a MarkerLab results file, not a study"))
      << e;
  e = errorOf([&] { readStudy(write("face.layout.json", kLayout)); });
  EXPECT_TRUE(has(e,
                  "face.layout.json: format: expected \"markerlab-study\", found "
                  "\"markerlab-layout\": this is a MarkerLab layout, not a study"))
      << e;
  e = errorOf([&] { readStudy(writeAs("t.c3d", "take.study.json", smallTake())); });
  EXPECT_TRUE(has(e, "take.study.json: this is a C3D take, not a study")) << e;
  e = errorOf([&] { readLayout(write("s.study.json", kStudy)); });
  EXPECT_TRUE(has(e, "this is a MarkerLab study, not a layout")) << e;
  e = errorOf([&] { readResults(write("l.json", kLayout)); });
  EXPECT_TRUE(has(e, "this is a MarkerLab layout, not a results file")) << e;
}

TEST_F(FileKinds, TheRegistryHasTheThreeTakeFormats) {
  ASSERT_EQ(takeReaders().size(), 3u);
  EXPECT_EQ(takeReaders()[0].name, "C3D");
  EXPECT_EQ(takeReaders()[1].name, "TRC");
  EXPECT_EQ(takeReaders()[2].name, "CSV");
  EXPECT_EQ(takeReaderByExtension("x.TrC"), &takeReaders()[1]);
  EXPECT_EQ(takeReaderByExtension("x.bvh"), nullptr);
}

}  // namespace
