// CSV takes (write, read back, and what a bad file is told) and readTake's dispatch.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "io/csv_take.h"
#include "io/file_error.h"
#include "io/take_io.h"
#include "temp_folder.h"

using namespace markerlab;
namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

class CsvTake : public test::TempFolderTest {
 protected:
  // The FileError message for reading `text`; fails the test when there is none.
  std::string errorFor(const std::string& text) {
    const fs::path path = write("bad.csv", text);
    try {
      readCsvTake(path);
    } catch (const FileError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("bad.csv"), std::string::npos) << message;
      return message;
    }
    ADD_FAILURE() << "expected FileError for:\n" << text;
    return {};
  }
};

Take sampleTake() {
  Take take;
  take.source = "made in a test";
  take.rateHz = 119.88;
  take.markerNames = {"HeadFront", "Matt:C7", "section4-2"};
  take.positionsMm.resize(4, 9);
  for (int f = 0; f < 4; ++f)
    for (int c = 0; c < 9; ++c)
      take.positionsMm(f, c) =
          std::sqrt(2.0) * (f + 1) * 1000.0 / (c + 3) - 1e-7 * c + (c == 4 ? 1e-300 : 0.0);
  take.positionsMm(0, 4) = -0.0;
  take.positionsMm(1, 5) = 1.0 / 3.0;
  take.positionsMm(2, 0) = 6.02214076e23;
  for (int c = 3; c < 6; ++c) take.positionsMm(1, c) = kNaN;  // a gap
  for (int c = 6; c < 9; ++c) take.positionsMm(3, c) = kNaN;
  return take;
}

// Same doubles bit for bit, NaN where NaN.
void expectIdentical(const FrameMatrix& a, const FrameMatrix& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index f = 0; f < a.rows(); ++f)
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      if (std::isnan(a(f, c))) {
        EXPECT_TRUE(std::isnan(b(f, c))) << f << "," << c;
        continue;
      }
      EXPECT_EQ(a(f, c), b(f, c)) << f << "," << c;
      EXPECT_EQ(std::signbit(a(f, c)), std::signbit(b(f, c))) << f << "," << c;
    }
}

TEST_F(CsvTake, RoundTripGivesIdenticalValuesAndGaps) {
  const Take take = sampleTake();
  const fs::path path = dir_ / "take.csv";
  writeCsvTake(path, take);
  const Take back = readCsvTake(path, 1.0);
  EXPECT_EQ(back.markerNames, take.markerNames);
  EXPECT_EQ(back.rateHz, take.rateHz) << "the rate comes from the comment line";
  EXPECT_EQ(back.source, path.string());
  expectIdentical(take.positionsMm, back.positionsMm);
  EXPECT_FALSE(back.valid(1, 1));
  EXPECT_FALSE(back.valid(3, 2));
  EXPECT_TRUE(back.valid(0, 0));
}

TEST_F(CsvTake, WrittenFormat) {
  Take take;
  take.rateHz = 100.0;
  take.markerNames = {"A"};
  take.positionsMm.resize(2, 3);
  take.positionsMm << 1.5, -2.0, 0.1, kNaN, kNaN, kNaN;
  const fs::path path = dir_ / "small.csv";
  writeCsvTake(path, take);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "# rate_hz=100\nframe,A_X,A_Y,A_Z\n0,1.5,-2,0.1\n1,,,\n");
}

TEST_F(CsvTake, ReadsGapsAsNaNAndUsesTheDefaultRate) {
  const Take take = readCsvTake(write("t.csv",
                                      "frame,a_X,a_Y,a_Z,b_X,b_Y,b_Z\r\n"
                                      "0,1,2,3,NaN,nan,\r\n"
                                      "1,4,,6, 7 ,8,9\r\n"),
                                50.0);
  EXPECT_EQ(take.rateHz, 50.0);
  ASSERT_EQ(take.frameCount(), 2);
  ASSERT_EQ(take.markerCount(), 2);
  EXPECT_TRUE(take.valid(0, 0));
  EXPECT_FALSE(take.valid(0, 1));
  // One missing cell makes the whole marker a gap.
  EXPECT_FALSE(take.valid(1, 0));
  EXPECT_TRUE(std::isnan(take.positionsMm(1, 0)));
  EXPECT_TRUE(std::isnan(take.positionsMm(1, 2)));
  EXPECT_EQ(take.position(1, 1), Eigen::Vector3d(7, 8, 9));
}

TEST_F(CsvTake, SpreadsheetByteOrderMarkIsSkipped) {
  const Take take = readCsvTake(write("bom.csv",
                                      "\xEF\xBB\xBF"
                                      "frame,a_X,a_Y,a_Z\n0,1,2,3\n"));
  EXPECT_EQ(take.markerNames, std::vector<std::string>{"a"});
  EXPECT_EQ(take.rateHz, 100.0);
}

TEST_F(CsvTake, BadCellNamesLineAndColumn) {
  const std::string message = errorFor("# rate_hz=100\nframe,a_X,a_Y,a_Z\n0,1,2,3\n1,1,abc,3\n");
  EXPECT_NE(message.find("line 4 column 3"), std::string::npos) << message;
  EXPECT_NE(message.find("expected a number, found 'abc'"), std::string::npos) << message;
  EXPECT_NE(message.find("a_Y"), std::string::npos) << message;
}

TEST_F(CsvTake, TrailingGarbageInANumberIsAnError) {
  const std::string message = errorFor("frame,a_X,a_Y,a_Z\n0,1.5x,2,3\n");
  EXPECT_NE(message.find("line 2 column 2"), std::string::npos) << message;
  EXPECT_NE(message.find("'1.5x'"), std::string::npos) << message;
}

TEST_F(CsvTake, InfinityIsNotANumber) {
  const std::string message = errorFor("frame,a_X,a_Y,a_Z\n0,inf,2,3\n");
  EXPECT_NE(message.find("line 2 column 2"), std::string::npos) << message;
}

TEST_F(CsvTake, WrongCellCount) {
  const std::string message =
      errorFor("frame,a_X,a_Y,a_Z,b_X,b_Y,b_Z\n0,1,2,3,4,5,6\n1,1,2,3,4,5,6,7,8,9\n");
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;
  EXPECT_NE(message.find("row has 10 cells, the header has 7"), std::string::npos) << message;
}

TEST_F(CsvTake, HeaderColumnsMustBeXYZInOrder) {
  std::string message = errorFor("frame,a_X,a_Z,a_Y\n");
  EXPECT_NE(message.find("line 1 column 3"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 'a_Y', found 'a_Z'"), std::string::npos) << message;
  message = errorFor("frame,a,b,c\n");
  EXPECT_NE(message.find("line 1 column 2"), std::string::npos) << message;
  message = errorFor("frame,a_X,a_Y\n");
  EXPECT_NE(message.find("3 per marker"), std::string::npos) << message;
  message = errorFor("time,a_X,a_Y,a_Z\n");
  EXPECT_NE(message.find("'frame'"), std::string::npos) << message;
  message = errorFor("# a comment\nframe,a_X,a_Y,a_Z,a_X,a_Y,a_Z\n");
  EXPECT_NE(message.find("line 2 column 5"), std::string::npos) << message;
  EXPECT_NE(message.find("'a' appears twice"), std::string::npos) << message;
}

TEST_F(CsvTake, FramesMustBeNumberedFromZero) {
  const std::string message = errorFor("frame,a_X,a_Y,a_Z\n0,1,2,3\n2,1,2,3\n");
  EXPECT_NE(message.find("line 3 column 1"), std::string::npos) << message;
  EXPECT_NE(message.find("expected frame index 1, found '2'"), std::string::npos) << message;
}

TEST_F(CsvTake, BadRateAndEmptyFile) {
  std::string message = errorFor("# rate_hz=fast\nframe,a_X,a_Y,a_Z\n");
  EXPECT_NE(message.find("line 1"), std::string::npos) << message;
  EXPECT_NE(message.find("'fast'"), std::string::npos) << message;
  message = errorFor("");
  EXPECT_NE(message.find("empty"), std::string::npos) << message;
}

TEST_F(CsvTake, NamesThatCannotBeColumnsAreRefusedOnWrite) {
  Take take;
  take.markerNames = {"a,b"};
  take.positionsMm.setZero(1, 3);
  EXPECT_THROW(writeCsvTake(dir_ / "x.csv", take), FileError);
  EXPECT_FALSE(fs::exists(dir_ / "x.csv"));
}

TEST_F(CsvTake, ReadTakeDispatchesByExtension) {
  const Take take = sampleTake();
  writeCsvTake(dir_ / "take.CSV", take);
  const Take back = readTake(dir_ / "take.CSV");
  EXPECT_EQ(back.markerNames, take.markerNames);
  expectIdentical(take.positionsMm, back.positionsMm);
}

TEST_F(CsvTake, ReadTakeRejectsOtherFormatsAndMissingFiles) {
  const fs::path xyz = write("take.xyz", "whatever");
  try {
    readTake(xyz);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("take.xyz: unsupported take format '.xyz', and the content is text beginning "
                                        "'whatever', not a take"),
              std::string::npos)
        << e.what();
  }
  try {
    readTake(dir_ / "missing.c3d");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.c3d: no such file"), std::string::npos)
        << e.what();
  }
}

}  // namespace
