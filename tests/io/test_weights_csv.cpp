#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/file_error.h"
#include "io/weights_csv.h"
#include "same_bits.h"
#include "temp_folder.h"
#include "test_data.h"

using namespace markerlab;
namespace fs = std::filesystem;

namespace {

class WeightsCsv : public test::TempFolderTest {
 protected:
  // The message of the FileError reading `contents` throws.
  std::string errorOf(const std::string& contents) const {
    const fs::path p = write("bad.weights.csv", contents);
    try {
      readWeightsCsv(p);
    } catch (const FileError& e) {
      EXPECT_EQ(e.path(), p);
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(p.string() + ": ", 0), 0u) << msg;
      return msg;
    }
    ADD_FAILURE() << "no FileError for:\n" << contents;
    return "";
  }
};

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

using test::sameBits;

void expectIdentical(const WeightTable& a, const WeightTable& b) {
  EXPECT_EQ(a.shapeNames, b.shapeNames);
  EXPECT_EQ(a.frames, b.frames);
  ASSERT_EQ(a.values.rows(), b.values.rows());
  ASSERT_EQ(a.values.cols(), b.values.cols());
  for (Eigen::Index r = 0; r < a.values.rows(); ++r)
    for (Eigen::Index c = 0; c < a.values.cols(); ++c)
      ASSERT_TRUE(sameBits(a.values(r, c), b.values(r, c)))
          << r << "," << c << ": " << a.values(r, c) << " vs " << b.values(r, c);
}

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
  return cells;
}

}  // namespace

TEST_F(WeightsCsv, ReadsTheVirtualActorPerformance) {
  MARKERLAB_REQUIRE_DATA(data);
  const fs::path file = data / "virtual-actors" / "A" / "performance.weights.csv";
  const WeightTable t = readWeightsCsv(file);
  ASSERT_EQ(t.shapeNames.size(), 47u);
  ASSERT_EQ(t.frames.size(), 1114u);
  ASSERT_EQ(t.values.rows(), 1114);
  ASSERT_EQ(t.values.cols(), 47);

  std::ifstream in(file);
  std::string header, row0, row;
  std::getline(in, header);
  std::getline(in, row0);
  const std::vector<std::string> names = splitCommas(header);
  EXPECT_EQ(std::vector<std::string>(names.begin() + 1, names.end()), t.shapeNames);
  EXPECT_EQ(t.shapeNames.front(), "browDown_L");
  EXPECT_EQ(t.shapeNames.back(), "noseSneer_R");
  for (std::size_t i = 0; i < t.frames.size(); ++i) ASSERT_EQ(t.frames[i], static_cast<int>(i));

  // Cells copied from the file's first and last rows.
  ASSERT_EQ(t.shapeIndex("jawOpen"), 20);
  EXPECT_EQ(t.values(0, t.shapeIndex("jawOpen")), 0.13725);
  EXPECT_EQ(t.values(0, t.shapeIndex("browInnerUp_L")), 0.12157);
  EXPECT_EQ(t.values(1113, t.shapeIndex("browInnerUp_L")), 0.58374);
  // And every cell of the first row against the text.
  const std::vector<std::string> cells = splitCommas(row0);
  ASSERT_EQ(cells.size(), 48u);
  for (std::size_t c = 1; c < cells.size(); ++c)
    EXPECT_EQ(t.values(0, static_cast<Eigen::Index>(c - 1)), std::stod(cells[c])) << c;
}

TEST_F(WeightsCsv, PerformanceRoundTripsExactly) {
  MARKERLAB_REQUIRE_DATA(data);
  const WeightTable t = readWeightsCsv(data / "virtual-actors" / "A" / "performance.weights.csv");
  const fs::path p = dir_ / "copy.weights.csv";
  writeWeightsCsv(p, t);
  expectIdentical(readWeightsCsv(p), t);
}

TEST_F(WeightsCsv, AnyDoubleRoundTripsBitForBit) {
  WeightTable t;
  t.shapeNames = {"jawOpen", "mouthSmile_L", "odd"};
  t.frames = {0, 3, 4, 1000};
  t.values.resize(4, 3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> w(-0.2, 1.2);
  for (Eigen::Index r = 0; r < 4; ++r)
    for (Eigen::Index c = 0; c < 3; ++c) t.values(r, c) = w(rng);
  t.values(0, 0) = 1.0 / 3.0;
  t.values(0, 1) = -0.0;
  t.values(0, 2) = std::numeric_limits<double>::denorm_min();
  t.values(1, 0) = std::numeric_limits<double>::max();
  t.values(1, 1) = 1e-300;
  t.values(1, 2) = 0.1 + 0.2;
  const fs::path p = dir_ / "t.weights.csv";
  writeWeightsCsv(p, t);
  expectIdentical(readWeightsCsv(p), t);

  std::ifstream in(p);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "frame,jawOpen,mouthSmile_L,odd");
  EXPECT_EQ(first, "0,0.3333333333333333,-0,5e-324");  // shortest forms, not %.17g
}

// The reader takes a MiB of lines at a time: a table of several MiB reads back bit for bit,
// and its lines are counted across the pieces (a fault on the last line names it).
TEST_F(WeightsCsv, ATableOfManyPiecesReadsBackBitForBit) {
  WeightTable t;
  t.shapeNames = {"jawOpen", "eyeBlink_L", "mouthSmile_R"};
  const int frames = 40000;
  t.values.resize(frames, 3);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> w(-0.1, 1.1);
  for (int f = 0; f < frames; ++f) {
    t.frames.push_back(2 * f);
    for (Eigen::Index c = 0; c < 3; ++c) t.values(f, c) = w(rng);
  }
  const fs::path p = dir_ / "long.weights.csv";
  writeWeightsCsv(p, t);
  ASSERT_GT(fs::file_size(p), 2u << 20);
  expectIdentical(readWeightsCsv(p), t);

  std::ofstream(p, std::ios::app) << "80000,0.5,x,0.5\n";
  try {
    readWeightsCsv(p);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_TRUE(contains(e.what(), "line 40002, column 3")) << e.what();
    EXPECT_TRUE(contains(e.what(), "weight of 'eyeBlink_L'")) << e.what();
  }
}

TEST_F(WeightsCsv, AcceptsSpreadsheetQuirks) {
  const WeightTable t = readWeightsCsv(write("excel.csv",
                                             "\xEF\xBB\xBF"
                                             "frame, a ,b\r\n0, 0.5 ,+1\r\n2,1e-3,0\r\n\r\n\n"));
  EXPECT_EQ(t.shapeNames, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(t.frames, (std::vector<int>{0, 2}));
  EXPECT_EQ(t.values(0, 0), 0.5);
  EXPECT_EQ(t.values(0, 1), 1.0);
  EXPECT_EQ(t.values(1, 0), 0.001);
}

TEST_F(WeightsCsv, HeaderOnlyIsAnEmptyTable) {
  const WeightTable t = readWeightsCsv(write("none.csv", "frame,a,b\n"));
  EXPECT_EQ(t.shapeNames.size(), 2u);
  EXPECT_EQ(t.values.rows(), 0);
  EXPECT_EQ(t.values.cols(), 2);
}

TEST_F(WeightsCsv, MissingFileSaysSo) {
  try {
    readWeightsCsv(dir_ / "absent.csv");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_TRUE(contains(e.what(), "absent.csv: no such file"));
  }
}

TEST_F(WeightsCsv, NonNumberNamesLineColumnAndShape) {
  const std::string msg = errorOf("frame,a,b\n0,0.1,0.2\n1,0.1,zero\n");
  EXPECT_TRUE(contains(msg, "line 3, column 3: expected a number (weight of 'b'), found 'zero'"));
  EXPECT_TRUE(contains(errorOf("frame,a,b\n0,,0.2\n"), "line 2, column 2"));
  EXPECT_TRUE(contains(errorOf("frame,a,b\n0,,0.2\n"), "empty cell"));
  EXPECT_TRUE(contains(errorOf("frame,a\n0,nan\n"), "line 2, column 2"));
  EXPECT_TRUE(contains(errorOf("frame,a\n0,0.5x\n"), "line 2, column 2"));
}

TEST_F(WeightsCsv, WrongCellCountNamesLineAndCounts) {
  const std::string msg = errorOf("frame,a,b\n0,0.1,0.2\n1,0.1\n");
  EXPECT_TRUE(contains(msg, "line 3: expected 3 cells (frame and 2 shapes), found 2"));
  EXPECT_TRUE(contains(errorOf("frame,a,b\n0,0.1,0.2,0.3\n"), "line 2: expected 3 cells"));
}

TEST_F(WeightsCsv, EmptyHeaderIsAnError) {
  EXPECT_TRUE(contains(errorOf(""), "line 1: empty header"));
  EXPECT_TRUE(contains(errorOf("\n0,1\n"), "line 1: empty header"));
  EXPECT_TRUE(contains(errorOf("frame\n0\n"), "line 1: expected at least one shape"));
  EXPECT_TRUE(
      contains(errorOf("time,a\n0,1\n"), "line 1, column 1: expected 'frame', found 'time'"));
  EXPECT_TRUE(contains(errorOf("frame,a,,b\n"), "line 1, column 3: empty shape name"));
}

TEST_F(WeightsCsv, DuplicateShapeNameNamesBothColumns) {
  EXPECT_TRUE(contains(errorOf("frame,a,b,a\n0,1,2,3\n"),
                       "line 1, column 4: duplicate shape name 'a' (also column 2)"));
}

TEST_F(WeightsCsv, FrameMustBeANonNegativeInteger) {
  EXPECT_TRUE(
      contains(errorOf("frame,a\n0,1\n1.5,1\n"),
               "line 3, column 1: expected a non-negative integer frame index, found '1.5'"));
  EXPECT_TRUE(contains(errorOf("frame,a\n-1,1\n"), "line 2, column 1"));
  EXPECT_TRUE(contains(errorOf("frame,a\nfirst,1\n"), "line 2, column 1"));
  EXPECT_TRUE(contains(errorOf("frame,a\n99999999999,1\n"), "line 2, column 1"));
}

TEST_F(WeightsCsv, FramesMustIncreaseStrictly) {
  EXPECT_TRUE(contains(errorOf("frame,a\n0,1\n5,1\n5,1\n"),
                       "line 4, column 1: frame 5 after frame 5: frames must increase strictly"));
  EXPECT_TRUE(
      contains(errorOf("frame,a\n0,1\n5,1\n3,1\n"), "line 4, column 1: frame 3 after frame 5"));
}

TEST_F(WeightsCsv, WriterRefusesTablesItCouldNotReadBack) {
  WeightTable t;
  t.shapeNames = {"a", "b"};
  t.frames = {0, 1};
  t.values = Eigen::MatrixXd::Zero(2, 2);
  writeWeightsCsv(dir_ / "ok.csv", t);

  WeightTable wrongSize = t;
  wrongSize.values = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW(writeWeightsCsv(dir_ / "x.csv", wrongSize), FileError);
  WeightTable comma = t;
  comma.shapeNames[1] = "b,c";
  EXPECT_THROW(writeWeightsCsv(dir_ / "x.csv", comma), FileError);
  WeightTable duplicate = t;
  duplicate.shapeNames[1] = "a";
  EXPECT_THROW(writeWeightsCsv(dir_ / "x.csv", duplicate), FileError);
  WeightTable order = t;
  order.frames = {1, 1};
  EXPECT_THROW(writeWeightsCsv(dir_ / "x.csv", order), FileError);
  WeightTable nan = t;
  nan.values(1, 1) = std::nan("");
  EXPECT_THROW(writeWeightsCsv(dir_ / "x.csv", nan), FileError);
  EXPECT_FALSE(fs::exists(dir_ / "x.csv"));
}
