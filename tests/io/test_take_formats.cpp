// Writing takes (C3D, TRC, CSV) and reading them back; the C3D features only long or wide
// takes use (LABELS2, LONG_FRAMES/TRIAL), subject prefixes, non-finite samples; TRC reading
// and its faults.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "io/c3d_reader.h"
#include "io/c3d_writer.h"
#include "io/file_error.h"
#include "io/take_io.h"
#include "io/trc_take.h"
#include "temp_folder.h"
#include "test_data.h"

using namespace markerlab;
namespace fs = std::filesystem;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

class TakeFormats : public test::TempFolderTest {
 protected:
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // The FileError message of reading `path` (readTake), checking that it names the file.
  static std::string errorOf(const fs::path& path) {
    try {
      readTake(path);
    } catch (const FileError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path.filename().string()), std::string::npos) << m;
      return m;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected FileError, got " << e.what();
      return {};
    }
    ADD_FAILURE() << "expected FileError for " << path;
    return {};
  }
};

// Same names, rate and samples; NaN where the other has NaN. `floatRounded`: compare with the
// expected values rounded to float (what C3D float storage keeps).
void expectEqualTakes(const Take& expected, const Take& actual, bool floatRounded) {
  ASSERT_EQ(actual.markerNames, expected.markerNames);
  EXPECT_EQ(actual.rateHz, floatRounded ? static_cast<double>(static_cast<float>(expected.rateHz))
                                        : expected.rateHz);
  ASSERT_EQ(actual.positionsMm.rows(), expected.positionsMm.rows());
  ASSERT_EQ(actual.positionsMm.cols(), expected.positionsMm.cols());
  long mismatches = 0;
  for (Eigen::Index f = 0; f < expected.positionsMm.rows(); ++f)
    for (Eigen::Index c = 0; c < expected.positionsMm.cols(); ++c) {
      double e = expected.positionsMm(f, c);
      if (floatRounded) e = static_cast<float>(e);
      const double a = actual.positionsMm(f, c);
      const bool same = std::isnan(e) ? std::isnan(a) : a == e;
      if (!same && ++mismatches <= 5) ADD_FAILURE() << "frame " << f << " column " << c << ": " << a << " vs " << e;
    }
  EXPECT_EQ(mismatches, 0);
}

// A small synthetic take: marker m at (m, 10 f, -0.125) + a fraction, one gap.
Take synthetic(int markers, int frames, double rate = 120.0) {
  Take t;
  t.rateHz = rate;
  for (int m = 0; m < markers; ++m) t.markerNames.push_back('M' + std::to_string(m));
  t.positionsMm.resize(frames, 3 * markers);
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < markers; ++m) {
      t.positionsMm(f, 3 * m) = m + 0.1 * f;
      t.positionsMm(f, 3 * m + 1) = 10.0 * f;
      t.positionsMm(f, 3 * m + 2) = -0.125 - 1e-3 * m;
    }
  if (frames > 2 && markers > 1) t.positionsMm.block(1, 3, 1, 3).setConstant(kNan);
  return t;
}

}  // namespace

// --- C3D writing --------------------------------------------------------------------------

TEST_F(TakeFormats, FacialSingThroughC3dReadsBackIdentical) {
  MARKERLAB_REQUIRE_DATA(data);
  const Take original = readC3d(data / "facial-sing" / "Facial-Sing.c3d");
  const fs::path out = dir_ / "copy.c3d";
  writeC3d(out, original);
  C3dInfo info;
  Eigen::MatrixXf residual;
  const Take copy = readC3d(out, &info, &residual);
  // Float storage in, float storage out: every coordinate is exactly the same.
  expectEqualTakes(original, copy, false);
  EXPECT_EQ(info.processor, "Intel");
  EXPECT_TRUE(info.floatStorage);
  EXPECT_EQ(info.pointScale, -1.0);
  EXPECT_EQ(info.units, "mm");
  EXPECT_EQ(info.frames, 3000);
  EXPECT_EQ(info.labelCount, 38);
  EXPECT_EQ(info.analogSamplesPerFrame, 0);
  EXPECT_EQ(info.parameterBlock, 2);
  EXPECT_EQ(info.nonFiniteSamples, 0);
  // Gaps are residual -1, valid samples residual 0 (Unlabeled1 has 2965 invalid frames).
  const int unlabeled = copy.markerIndex("Unlabeled1");
  ASSERT_GE(unlabeled, 0);
  EXPECT_EQ((residual.col(unlabeled).array() == -1.0f).count(), 2965);
  EXPECT_EQ((residual.array() == 0.0f).count() + (residual.array() == -1.0f).count(),
            residual.size());
}

TEST_F(TakeFormats, IntegerC3dThroughC3dKeepsEveryValue) {
  MARKERLAB_REQUIRE_DATA(data);
  for (const char* file : {"sample01_Eb015pi.c3d", "sample02_sgi_int.c3d", "sample01_Eb015vr.c3d"}) {
    const Take original = readC3d(data / "c3d" / file);
    const fs::path out = dir_ / "copy.c3d";
    writeC3d(out, original);
    expectEqualTakes(original, readC3d(out), true);
  }
}

TEST_F(TakeFormats, SyntheticDoublesRoundToFloat) {
  const Take t = synthetic(3, 5, 59.94);
  writeC3d(dir_ / "t.c3d", t);
  const Take back = readC3d(dir_ / "t.c3d");
  expectEqualTakes(t, back, true);
  EXPECT_FALSE(back.valid(1, 1));
  EXPECT_TRUE(back.valid(1, 0));
}

TEST_F(TakeFormats, MoreThan255LabelsGoToLabels2) {
  const Take t = synthetic(300, 3);
  const std::string bytes = c3dBytes(t);
  EXPECT_NE(bytes.find("LABELS2"), std::string::npos);
  EXPECT_EQ(bytes.find("LABELS3"), std::string::npos);
  writeC3d(dir_ / "wide.c3d", t);
  C3dInfo info;
  const Take back = readC3d(dir_ / "wide.c3d", &info);
  EXPECT_EQ(info.labelCount, 300);
  EXPECT_EQ(back.markerNames[255], "M255");
  EXPECT_EQ(back.markerNames[299], "M299");
  expectEqualTakes(t, back, true);
}

TEST_F(TakeFormats, MoreThan65535FramesUseLongFramesAndTrialFields) {
  const Take t = synthetic(2, 70001, 1000.0);
  const std::string bytes = c3dBytes(t);
  EXPECT_NE(bytes.find("LONG_FRAMES"), std::string::npos);
  EXPECT_NE(bytes.find("ACTUAL_END_FIELD"), std::string::npos);
  writeC3d(dir_ / "long.c3d", t);
  C3dInfo info;
  const Take back = readC3d(dir_ / "long.c3d", &info);
  EXPECT_EQ(back.frameCount(), 70001);
  EXPECT_EQ(info.frames, 70001);
  EXPECT_EQ(info.firstFrame, 1);
  EXPECT_EQ(info.lastFrame, 70001);
  expectEqualTakes(t, back, true);
}

// A take whose point data reaches past the file's start (kStartBytes, 32 MiB) is read in
// pieces of 16 MiB of frames: every frame comes back, the gaps and residual words of the last
// pieces included, and a file cut short is still refused before anything is read.
TEST_F(TakeFormats, ATakeLongerThanTheFilesStartIsReadInPieces) {
  Take t = synthetic(16, 270000, 1000.0);  // 256 bytes a frame: 69 MB, five pieces
  t.positionsMm.block(200000, 3 * 5, 1, 3).setConstant(kNan);
  t.positionsMm.block(269999, 3 * 15, 1, 3).setConstant(kNan);
  writeC3d(dir_ / "long.c3d", t);
  ASSERT_GT(fs::file_size(dir_ / "long.c3d"), 2 * (std::size_t{32} << 20));
  Eigen::MatrixXf words;
  C3dInfo info;
  const Take back = readC3d(dir_ / "long.c3d", &info, &words);
  EXPECT_EQ(info.frames, 270000);
  expectEqualTakes(t, back, true);
  ASSERT_EQ(words.rows(), 270000);
  EXPECT_EQ(words(200000, 5), -1.0f);
  EXPECT_EQ(words(269999, 15), -1.0f);
  EXPECT_EQ(words(269999, 14), 0.0f);
  EXPECT_EQ((words.array() < 0.0f).count(), 3);  // and synthetic()'s gap in frame 1

  fs::resize_file(dir_ / "long.c3d", fs::file_size(dir_ / "long.c3d") - 1000);
  EXPECT_NE(errorOf(dir_ / "long.c3d").find("the file ends in frame"), std::string::npos);
}

// Takes of more text than one written piece (4 MiB) go out piece by piece and read back, line
// by line, as every other take does: every value and gap, in TRC and in CSV.
TEST_F(TakeFormats, TextTakesOfManyPiecesReadBackIdentical) {
  Take t = synthetic(16, 30000);  // about 10 MB of text
  t.positionsMm.block(29999, 3 * 15, 1, 3).setConstant(kNan);
  for (const char* name : {"many.trc", "many.csv"}) {
    writeTake(dir_ / name, t);
    ASSERT_GT(fs::file_size(dir_ / name), std::size_t{8} << 20) << name;
    Take back = readTake(dir_ / name);
    back.source = t.source;
    expectEqualTakes(t, back, false);
  }
}

TEST_F(TakeFormats, NonFiniteCoordinatesInFloatStorageAreCountedGaps) {
  const Take t = synthetic(2, 4);
  std::string bytes = c3dBytes(t);
  // The data starts at header word 9's block; frame 2, point 0: x = NaN; frame 3 point 1: z = inf.
  const std::size_t data = (static_cast<unsigned char>(bytes[16]) - 1u) * 512u;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(&bytes[data + (2 * 2 + 0) * 16 + 0], &nan, 4);
  std::memcpy(&bytes[data + (3 * 2 + 1) * 16 + 8], &inf, 4);
  const fs::path p = write("nonfinite.c3d", bytes);
  C3dInfo info;
  const Take back = readC3d(p, &info);
  EXPECT_EQ(info.nonFiniteSamples, 2);
  EXPECT_FALSE(back.valid(2, 0));
  EXPECT_FALSE(back.valid(3, 1));
  EXPECT_TRUE(std::isnan(back.positionsMm(2, 1)) && std::isnan(back.positionsMm(3, 5)));
  EXPECT_TRUE(back.valid(2, 1));
  TakeReadInfo takeInfo;
  readTakeWithInfo(p, takeInfo);
  EXPECT_EQ(takeInfo.nonFiniteSamples, 2);
}

TEST_F(TakeFormats, C3dWriterRefusesWhatC3dCannotHold) {
  Take t = synthetic(2, 3);
  t.markerNames[1] = "";
  try {
    writeC3d(dir_ / "bad.c3d", t);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write the label '' of marker 1 as C3D"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad.c3d"));
  t = synthetic(2, 3);
  t.rateHz = 0;
  EXPECT_THROW(writeC3d(dir_ / "bad.c3d", t), FileError);
  EXPECT_THROW(writeC3d(dir_ / "bad.c3d", synthetic(0, 3)), FileError);
  EXPECT_THROW(writeC3d(dir_ / "bad.c3d", synthetic(2, 0)), FileError);
  EXPECT_FALSE(fs::exists(dir_ / "bad.c3d"));
}

// --- Subject prefixes ----------------------------------------------------------------------

TEST_F(TakeFormats, CommonSubjectPrefixIsStrippedWhenLoadingATake) {
  MARKERLAB_REQUIRE_DATA(data);
  TakeReadInfo info;
  const Take take = readTakeWithInfo(data / "c3d" / "sample04_sub_labels.c3d", info);
  EXPECT_EQ(info.subjectPrefix, "Matt:");
  ASSERT_EQ(info.originalNames.size(), 114u);
  EXPECT_EQ(info.originalNames[0], "Matt:C7");
  EXPECT_EQ(take.markerNames[0], "C7");
  EXPECT_EQ(take.markerNames[24], "N");  // unprefixed in the file
  EXPECT_EQ(take.markerIndex("LHipPower"), 112);
  EXPECT_EQ(take.markerIndex("Matt:C7"), -1);
  // readC3d itself keeps the labels as written.
  EXPECT_EQ(readC3d(data / "c3d" / "sample04_sub_labels.c3d").markerNames[0], "Matt:C7");
}

TEST_F(TakeFormats, PrefixIsKeptUnlessEveryLabelHasIt) {
  Take t = synthetic(2, 2);
  t.markerNames = {"A:x", "B:y"};
  EXPECT_EQ(stripSubjectPrefix(t), "");
  EXPECT_EQ(t.markerNames, (std::vector<std::string>{"A:x", "B:y"}));
  t.markerNames = {"A:x", "A:"};
  EXPECT_EQ(stripSubjectPrefix(t), "");
  t.markerNames = {"A:x", "x"};  // stripping would make a duplicate
  EXPECT_EQ(stripSubjectPrefix(t), "");
  EXPECT_EQ(t.markerNames, (std::vector<std::string>{"A:x", "x"}));
  t.markerNames = {"A:x", "y"};  // half prefixed: could be a name with a colon
  EXPECT_EQ(stripSubjectPrefix(t), "");
  t.markerNames = {"A:x", "A:z", "y"};  // an unprefixed trajectory beside the subject's markers
  EXPECT_EQ(stripSubjectPrefix(t), "A:");
  EXPECT_EQ(t.markerNames, (std::vector<std::string>{"x", "z", "y"}));
  t.markerNames = {"Actor:Brow_L", "Actor:Brow_R"};
  EXPECT_EQ(stripSubjectPrefix(t), "Actor:");
  EXPECT_EQ(t.markerNames, (std::vector<std::string>{"Brow_L", "Brow_R"}));
}

// --- TRC ------------------------------------------------------------------------------------

TEST_F(TakeFormats, FacialSingThroughTrcAndCsvReadsBackIdentical) {
  MARKERLAB_REQUIRE_DATA(data);
  const Take original = readC3d(data / "facial-sing" / "Facial-Sing.c3d");
  for (const char* name : {"copy.trc", "copy.csv", "copy.c3d"}) {
    writeTake(dir_ / name, original);
    expectEqualTakes(original, readTake(dir_ / name), false);
  }
}

TEST_F(TakeFormats, TrcHeaderAndRowsAsWritten) {
  writeTrcTake(dir_ / "t.trc", synthetic(2, 3, 100.0));
  const std::string text = read(dir_ / "t.trc");
  EXPECT_EQ(text,
            "PathFileType\t4\t(X/Y/Z)\tt.trc\n"
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
            "\tOrigNumFrames\n"
            "100\t100\t3\t2\tmm\t100\t1\t3\n"
            "Frame#\tTime\tM0\t\t\tM1\t\t\n"
            "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
            "\n"
            "1\t0\t0\t0\t-0.125\t1\t0\t-0.126\n"
            "2\t0.01\t0.1\t10\t-0.125\t\t\t\n"
            "3\t0.02\t0.2\t20\t-0.125\t1.2\t20\t-0.126\n");
}

TEST_F(TakeFormats, TrcInMetresWithShortRowsAndGaps) {
  const fs::path p = write("m.trc",
                           "PathFileType\t4\t(X/Y/Z)\tm.trc\r\n"
                           "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\r\n"
                           "60.00\t60.00\t3\t2\tm\r\n"
                           "Frame#\tTime\tNose\t\t\tChin\t\t\t\r\n"
                           "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\r\n"
                           "1\t0.000\t0.1\t0.2\t1.5\t0.1\t0.25\t1.4\t\r\n"
                           "2\t0.017\t0.1\t0.2\t1.5\r\n"
                           "3\t0.033\t\t0.2\t1.5\tNaN\t0.25\t1.4\r\n");
  const Take t = readTake(p);
  EXPECT_EQ(t.markerNames, (std::vector<std::string>{"Nose", "Chin"}));
  EXPECT_EQ(t.rateHz, 60.0);
  ASSERT_EQ(t.frameCount(), 3);
  EXPECT_DOUBLE_EQ(t.positionsMm(0, 0), 100.0);
  EXPECT_DOUBLE_EQ(t.positionsMm(0, 4), 250.0);
  EXPECT_DOUBLE_EQ(t.positionsMm(0, 5), 1400.0);
  EXPECT_TRUE(t.valid(1, 0));
  EXPECT_FALSE(t.valid(1, 1));  // the row ends early
  EXPECT_FALSE(t.valid(2, 0));  // one empty cell makes the whole marker a gap
  EXPECT_TRUE(std::isnan(t.positionsMm(2, 1)));
  EXPECT_FALSE(t.valid(2, 1));
}

TEST_F(TakeFormats, TrcInCentimetres) {
  const fs::path p = write("cm.trc",
                           "PathFileType\t4\t(X/Y/Z)\tcm.trc\n"
                           "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
                           "100\t100\t1\t1\tcm\n"
                           "Frame#\tTime\tA\t\t\n"
                           "\t\tX1\tY1\tZ1\n"
                           "1\t0\t1.5\t-2\t3\n");
  const Take t = readTake(p);
  EXPECT_EQ(t.position(0, 0), Eigen::Vector3d(15.0, -20.0, 30.0));
}

TEST_F(TakeFormats, DamagedTrcFilesNameTheFault) {
  const std::string head =
      "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n";
  const std::string names = "Frame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n";
  const std::string rows = "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\n";
  struct Case {
    const char* file;
    std::string text;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"empty.trc", "", "the file is empty"},
      {"csv.trc", "frame,a_X\n", "line 1: expected 'PathFileType'"},
      {"short.trc", head, "line 3: the file ends in the header"},
      {"truncated.trc", head + "100\t100\t3\t2\tmm\n" + names + rows,
       "the file has 2 data rows but NumFrames is 3 (truncated?)"},
      {"extra.trc", head + "100\t100\t1\t2\tmm\n" + names + rows,
       "line 7 column 1: more data rows than NumFrames 1"},
      {"units.trc", head + "100\t100\t2\t2\tinch\n" + names + rows,
       "line 3 column 5: unknown Units 'inch' (expected mm, cm or m)"},
      {"rate.trc", head + "fast\t100\t2\t2\tmm\n" + names + rows,
       "line 3 column 1: expected a number for 'DataRate', found 'fast'"},
      {"rate0.trc", head + "0\t100\t2\t2\tmm\n" + names + rows,
       "line 3 column 1: expected a positive DataRate"},
      {"markers.trc", head + "100\t100\t2\t3\tmm\n" + names + rows,
       "line 4 column 3: line 4 names 2 markers but NumMarkers is 3"},
      {"frames.trc", head + "100\t100\t-2\t2\tmm\n" + names + rows,
       "line 3 column 3: expected a whole number >= 0 for 'NumFrames', found '-2'"},
      {"nokey.trc",
       "PathFileType\t4\n DataRate\tNumFrames\tNumMarkers\n100\t2\t2\n" + names + rows,
       "line 2: the header has no 'Units'"},
      {"cell.trc", head + "100\t100\t2\t2\tmm\n" + names + "1\t0\t1\t2\t3\t4\t5x\t6\n",
       "line 6 column 7: expected a number, found '5x' (marker 'B'"},
      {"wide.trc", head + "100\t100\t1\t2\tmm\n" + names + "1\t0\t1\t2\t3\t4\t5\t6\t7\n",
       "line 6 column 9: the row has 9 cells, more than the 8"},
      {"dup.trc", head + "100\t100\t2\t2\tmm\nFrame#\tTime\tA\t\t\tA\t\t\n\t\tX1\n" + rows,
       "line 4 column 6: marker 'A' appears twice (also at column 3"},
      {"misplaced.trc", head + "100\t100\t2\t2\tmm\nFrame#\tTime\tA\tB\t\t\n\t\tX1\n" + rows,
       "line 4 column 4: marker name 'B' is not at the start of an X/Y/Z column triple"},
      {"noframe.trc", head + "100\t100\t2\t2\tmm\nFrame\tTime\tA\t\t\tB\n\t\tX1\n" + rows,
       "line 4 column 1: expected 'Frame#<tab>Time'"},
      {"frameno.trc", head + "100\t100\t2\t2\tmm\n" + names + "one\t0\t1\t2\t3\t4\t5\t6\n",
       "line 6 column 1: expected a frame number, found 'one'"},
  };
  for (const Case& c : cases) {
    const std::string m = errorOf(write(c.file, c.text));
    EXPECT_NE(m.find(c.message), std::string::npos) << c.file << ": " << m;
  }
}

TEST_F(TakeFormats, TrcWriterRefusesNamesWithTabs) {
  Take t = synthetic(2, 2);
  t.markerNames[0] = "a\tb";
  EXPECT_THROW(writeTrcTake(dir_ / "x.trc", t), FileError);
  EXPECT_FALSE(fs::exists(dir_ / "x.trc"));
}

TEST_F(TakeFormats, WriteTakeKnowsTheFormatsByExtension) {
  const Take t = synthetic(2, 3);
  writeTake(dir_ / "UPPER.TRC", t);
  expectEqualTakes(t, readTake(dir_ / "UPPER.TRC"), false);
  try {
    writeTake(dir_ / "x.bvh", t);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "unsupported take format '.bvh' (expected .c3d, .trc or .csv to write)"),
              std::string::npos)
        << e.what();
  }
}
