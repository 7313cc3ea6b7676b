// The C3D reader against the c3d.org samples (values from data/c3d/README.md), the facial
// capture Facial-Sing (data/facial-sing/README.md) and damaged copies made here.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "io/c3d_reader.h"
#include "io/file_error.h"
#include "io/take_io.h"
#include "same_bits.h"
#include "test_data.h"

using namespace markerlab;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<unsigned char>;

Bytes readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const fs::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// A folder for damaged copies, removed when the test ends.
class TempDir {
 public:
  TempDir() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("markerlab_c3d_" + std::string(test->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Where a parameter sits in a well-formed Intel file, to damage it on purpose. Independent of
// the reader's own walk, so that a bug there cannot hide itself.
struct Record {
  std::size_t start = 0;        // the name-length byte
  std::size_t offsetField = 0;  // the int16 next-record offset
  std::size_t data = 0;         // the first value
  std::vector<int> dims;
};

std::int16_t intelI16(const Bytes& b, std::size_t at) {
  return static_cast<std::int16_t>(b[at] | b[at + 1] << 8);
}

void setIntelI16(Bytes& b, std::size_t at, int value) {
  b[at] = static_cast<unsigned char>(value & 0xFF);
  b[at + 1] = static_cast<unsigned char>((value >> 8) & 0xFF);
}

std::optional<Record> findIntelParameter(const Bytes& b, const std::string& group,
                                         const std::string& name) {
  std::vector<std::pair<int, std::string>> groups;
  std::vector<std::pair<std::pair<int, std::string>, Record>> params;
  std::size_t pos = static_cast<std::size_t>(b[0] - 1) * 512 + 4;
  while (pos + 2 < b.size()) {
    const int length = std::abs(static_cast<int>(static_cast<std::int8_t>(b[pos])));
    if (length == 0) break;
    const int id = static_cast<std::int8_t>(b[pos + 1]);
    const std::string recordName(reinterpret_cast<const char*>(&b[pos + 2]),
                                 static_cast<std::size_t>(length));
    Record r;
    r.start = pos;
    r.offsetField = pos + 2 + static_cast<std::size_t>(length);
    const int offset = intelI16(b, r.offsetField);
    if (id < 0) {
      groups.emplace_back(-id, recordName);
    } else {
      const std::size_t rank = b[r.offsetField + 3];
      for (std::size_t d = 0; d < rank; ++d) r.dims.push_back(b[r.offsetField + 4 + d]);
      r.data = r.offsetField + 4 + rank;
      params.push_back({{id, recordName}, r});
    }
    if (offset <= 0) break;
    pos = r.offsetField + static_cast<std::size_t>(offset);
  }
  for (const auto& [groupId, groupName] : groups)
    if (groupName == group)
      for (const auto& [key, record] : params)
        if (key.first == groupId && key.second == name) return record;
  return std::nullopt;
}

// Runs readC3d on a damaged file: it must throw FileError naming the file (never crash or
// throw anything else). Returns the message.
std::string expectFileError(const fs::path& path) {
  try {
    readC3d(path);
  } catch (const FileError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.filename().string()), std::string::npos) << message;
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected FileError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected FileError for " << path;
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct C3dCase {
  const char* file;
  const char* processor;
  bool floatStorage;
  double scale;
  int points;
  int labels;
  int frames;
  int firstFrame, lastFrame;
  double rateHz;
  int analog;
  int parameterBlock;
  int dataStartBlock;
  const char* label0;
  int validFrames0;
  int firstValid0;
  double x, y, z;  // point 0 at its first valid frame
  int validSamples;
  int allSamples;
  float residual00;  // point 0, frame 0
};

// data/c3d/README.md, both tables. One row per file, so kept as a table.
// clang-format off
const C3dCase kCases[] = {
  // file, processor, float, scale, points, labels, frames, first, last, rate, analog, param block, data block,
  // label 0, valid frames of point 0, its first valid frame, x, y, z, valid samples, all samples, residual word
  {"sample01_Eb015pi.c3d", "Intel", false, 0.0833333, 26, 48, 450, 1, 450, 50, 64, 2, 11, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample01_Eb015pr.c3d", "Intel", true, -0.0833333, 26, 48, 450, 1, 450, 50, 64, 2, 11, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample01_Eb015si.c3d", "MIPS", false, 0.0833333, 26, 48, 450, 1, 450, 50, 64, 2, 11, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample01_Eb015sr.c3d", "MIPS", true, -0.0833333, 26, 48, 450, 1, 450, 50, 64, 2, 11, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample01_Eb015vi.c3d", "DEC", false, 0.0833333, 26, 48, 450, 1, 450, 50, 64, 2, 11, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample01_Eb015vr.c3d", "DEC", true, -0.0833333, 26, 48, 450, 1, 450, 50, 64, 2, 11, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample02_pc_int.c3d", "Intel", false, 0.281182, 36, 75, 89, 1, 89, 50, 64, 2, 13, "RFT1", 61, 10, 363.57, 361.04, 81.54, 2976, 3204, -1},
  {"sample02_pc_real.c3d", "Intel", true, -0.281182, 36, 75, 89, 1, 89, 50, 64, 2, 13, "RFT1", 61, 10, 363.57, 361.04, 81.54, 2976, 3204, -1},
  {"sample02_dec_int.c3d", "DEC", false, 0.281182, 36, 75, 89, 1, 89, 50, 64, 2, 13, "RFT1", 61, 10, 363.57, 361.04, 81.54, 2976, 3204, -1},
  {"sample02_dec_real.c3d", "DEC", true, -0.281182, 36, 75, 89, 1, 89, 50, 64, 2, 13, "RFT1", 61, 10, 363.57, 361.04, 81.54, 2976, 3204, -1},
  {"sample02_sgi_int.c3d", "MIPS", false, 0.281182, 36, 75, 89, 1, 89, 50, 64, 2, 13, "RFT1", 61, 10, 363.57, 361.04, 81.54, 2976, 3204, -1},
  {"sample02_sgi_real.c3d", "MIPS", true, -0.281182, 36, 75, 89, 1, 89, 50, 64, 2, 13, "RFT1", 61, 10, 363.57, 361.04, 81.54, 2976, 3204, -1},
  {"sample08_TESTAPI.c3d", "Intel", false, 0.0833333, 26, 48, 450, 1, 450, 50, 64, 2, 11, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample08_TESTBPI.c3d", "Intel", false, 0.0833333, 26, 48, 450, 1, 450, 50, 64, 11, 20, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample08_TESTCPI.c3d", "Intel", false, 0.0833333, 26, 48, 450, 1, 450, 50, 64, 2, 20, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample08_TESTDPI.c3d", "Intel", false, 0.0833333, 26, 48, 450, 1, 450, 50, 64, 7, 20, "RFT1", 450, 0, 248.58, 226.83, 37.42, 11474, 11700, 15888},
  {"sample04_sub_labels.c3d", "DEC", false, 0.0804968, 114, 114, 333, 1, 333, 60, 720, 2, 43, "Matt:C7", 245, 0, 2309.13, 233.28, 1240.70, 18209, 37962, 0},
  {"sample18_bad_parameter_section.c3d", "Intel", false, 0.0889551, 45, 45, 332, 1, 332, 120, 320, 2, 12, "P1", 332, 0, -587.37, 234.13, 526.26, 8896, 14940, 7182},
};
// clang-format on

// The README rounds coordinates to 0.01 and scales to 6 significant digits.
constexpr double kCoordinateTolerance = 0.005 + 1e-9;
constexpr double kScaleTolerance = 5e-7;

class C3dSample : public ::testing::TestWithParam<C3dCase> {};

TEST_P(C3dSample, MatchesTheReadme) {
  MARKERLAB_REQUIRE_DATA(data);
  const C3dCase& c = GetParam();
  C3dInfo info;
  Eigen::MatrixXf residual;
  const Take take = readC3d(data / "c3d" / c.file, &info, &residual);

  EXPECT_EQ(info.processor, c.processor);
  EXPECT_EQ(info.floatStorage, c.floatStorage);
  EXPECT_NEAR(info.pointScale, c.scale, kScaleTolerance);
  EXPECT_EQ(info.pointsUsed, c.points);
  EXPECT_EQ(info.labelCount, c.labels);
  EXPECT_EQ(info.frames, c.frames);
  EXPECT_EQ(info.firstFrame, c.firstFrame);
  EXPECT_EQ(info.lastFrame, c.lastFrame);
  EXPECT_EQ(info.rateHz, c.rateHz);
  EXPECT_EQ(info.analogSamplesPerFrame, c.analog);
  EXPECT_EQ(info.parameterBlock, c.parameterBlock);
  EXPECT_EQ(info.dataStartBlock, c.dataStartBlock);
  EXPECT_EQ(info.units, "mm");

  EXPECT_EQ(take.source, (data / "c3d" / c.file).string());
  EXPECT_EQ(take.rateHz, c.rateHz);
  ASSERT_EQ(take.markerCount(), c.points);
  ASSERT_EQ(take.frameCount(), c.frames);
  ASSERT_EQ(take.positionsMm.cols(), 3 * c.points);
  ASSERT_EQ(residual.rows(), c.frames);
  ASSERT_EQ(residual.cols(), c.points);
  EXPECT_EQ(take.markerNames[0], c.label0);
  EXPECT_EQ(residual(0, 0), c.residual00);

  int valid0 = 0;
  int firstValid0 = -1;
  for (int f = 0; f < take.frameCount(); ++f)
    if (take.valid(f, 0)) {
      ++valid0;
      if (firstValid0 < 0) firstValid0 = f;
    }
  EXPECT_EQ(valid0, c.validFrames0);
  ASSERT_EQ(firstValid0, c.firstValid0);
  const Eigen::Vector3d p = take.position(firstValid0, 0);
  EXPECT_NEAR(p.x(), c.x, kCoordinateTolerance);
  EXPECT_NEAR(p.y(), c.y, kCoordinateTolerance);
  EXPECT_NEAR(p.z(), c.z, kCoordinateTolerance);

  int validSamples = 0;
  for (int f = 0; f < take.frameCount(); ++f)
    for (int m = 0; m < take.markerCount(); ++m) {
      const bool valid = take.valid(f, m);
      validSamples += valid ? 1 : 0;
      // A gap is NaN in all three coordinates (never 0) exactly where the residual word is
      // negative.
      EXPECT_EQ(valid, residual(f, m) >= 0.0f) << "frame " << f << " point " << m;
      if (!valid) {
        EXPECT_TRUE(std::isnan(take.positionsMm(f, 3 * m)));
        EXPECT_TRUE(std::isnan(take.positionsMm(f, 3 * m + 1)));
        EXPECT_TRUE(std::isnan(take.positionsMm(f, 3 * m + 2)));
      }
    }
  EXPECT_EQ(validSamples, c.validSamples);
  EXPECT_EQ(take.frameCount() * take.markerCount(), c.allSamples);
}

std::string caseName(const ::testing::TestParamInfo<C3dCase>& info) {
  std::string name = fs::path(info.param.file).stem().string();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(C3dOrg, C3dSample, ::testing::ValuesIn(kCases), caseName);

// Both takes have the same markers and frames, the same gaps, and positions within tolerance.
void expectSameTake(const Take& a, const Take& b, double tolerance) {
  ASSERT_EQ(a.markerNames, b.markerNames);
  ASSERT_EQ(a.frameCount(), b.frameCount());
  double worst = 0.0;
  int gapMismatches = 0;
  for (int f = 0; f < a.frameCount(); ++f)
    for (int m = 0; m < a.markerCount(); ++m) {
      if (a.valid(f, m) != b.valid(f, m)) {
        ++gapMismatches;
        continue;
      }
      if (a.valid(f, m))
        worst = std::max(worst, (a.position(f, m) - b.position(f, m)).cwiseAbs().maxCoeff());
    }
  EXPECT_EQ(gapMismatches, 0) << b.source << " vs " << a.source;
  EXPECT_LE(worst, tolerance) << b.source << " vs " << a.source;
}

TEST(C3dVariants, Sample01VariantsDecodeToTheSamePoints) {
  MARKERLAB_REQUIRE_DATA(data);
  const Take reference = readC3d(data / "c3d" / "sample01_Eb015pi.c3d");
  for (const char* file : {"sample01_Eb015pr.c3d", "sample01_Eb015si.c3d", "sample01_Eb015sr.c3d",
                           "sample01_Eb015vi.c3d", "sample01_Eb015vr.c3d"})
    expectSameTake(reference, readC3d(data / "c3d" / file), 1e-4);
}

TEST(C3dVariants, Sample02VariantsAgreeWithinOneIntegerStep) {
  MARKERLAB_REQUIRE_DATA(data);
  C3dInfo info;
  const Take reference = readC3d(data / "c3d" / "sample02_pc_int.c3d", &info);
  for (const char* file : {"sample02_pc_real.c3d", "sample02_dec_int.c3d", "sample02_dec_real.c3d",
                           "sample02_sgi_int.c3d", "sample02_sgi_real.c3d"})
    expectSameTake(reference, readC3d(data / "c3d" / file), std::abs(info.pointScale) + 1e-3);
}

TEST(C3dVariants, Sample08FollowsTheHeaderPointers) {
  MARKERLAB_REQUIRE_DATA(data);
  const Take reference = readC3d(data / "c3d" / "sample01_Eb015pi.c3d");
  for (const char* file : {"sample08_TESTAPI.c3d", "sample08_TESTBPI.c3d", "sample08_TESTCPI.c3d",
                           "sample08_TESTDPI.c3d"})
    expectSameTake(reference, readC3d(data / "c3d" / file), 0.0);
}

TEST(C3dLabels, LabelsBeyondPointsUsedAreNotPoints) {
  MARKERLAB_REQUIRE_DATA(data);
  const Take take = readC3d(data / "c3d" / "sample01_Eb015pi.c3d");
  ASSERT_EQ(take.markerCount(), 26);
  for (const std::string& name : take.markerNames) {
    EXPECT_FALSE(name.empty());
    EXPECT_NE(name.back(), ' ') << "labels are trimmed";
  }
}

TEST(C3dLabels, SubjectPrefixesAreKept) {
  MARKERLAB_REQUIRE_DATA(data);
  const Take take = readC3d(data / "c3d" / "sample04_sub_labels.c3d");
  EXPECT_EQ(take.markerIndex("Matt:C7"), 0);
}

// --- Facial-Sing -----------------------------------------------------------------------

struct GapStats {
  int invalid = 0;
  int runs = 0;
  int longest = 0;
  std::vector<std::pair<int, int>> firstRuns;  // (start, length), at most three
};

GapStats gapStats(const Take& take, int marker) {
  GapStats s;
  int runStart = -1;
  const auto endRun = [&](int f) {
    const int length = f - runStart;
    ++s.runs;
    s.longest = std::max(s.longest, length);
    if (s.firstRuns.size() < 3) s.firstRuns.emplace_back(runStart, length);
    runStart = -1;
  };
  for (int f = 0; f < take.frameCount(); ++f) {
    if (take.valid(f, marker)) {
      if (runStart >= 0) endRun(f);
      continue;
    }
    ++s.invalid;
    if (runStart < 0) runStart = f;
  }
  if (runStart >= 0) endRun(take.frameCount());
  return s;
}

struct GapCase {
  const char* marker;
  int invalid;
  int runs;
  int longest;
  std::vector<std::pair<int, int>> firstRuns;
};

TEST(FacialSing, MatchesTheReadme) {
  MARKERLAB_REQUIRE_DATA(data);
  C3dInfo info;
  const Take take = readC3d(data / "facial-sing" / "Facial-Sing.c3d", &info);
  EXPECT_EQ(info.processor, "Intel");
  EXPECT_TRUE(info.floatStorage);
  EXPECT_EQ(info.pointScale, -1.0);
  EXPECT_EQ(info.analogSamplesPerFrame, 0);
  EXPECT_EQ(info.units, "mm");
  ASSERT_EQ(take.markerCount(), 38);
  ASSERT_EQ(take.frameCount(), 3000);
  EXPECT_EQ(take.rateHz, 100.0);
  EXPECT_EQ(take.markerNames[0], "root-1");
  const Eigen::Vector3d p = take.position(0, 0);
  EXPECT_NEAR(p.x(), 114.80, kCoordinateTolerance);
  EXPECT_NEAR(p.y(), -183.47, kCoordinateTolerance);
  EXPECT_NEAR(p.z(), 1101.28, kCoordinateTolerance);

  const std::vector<GapCase> gaps = {
      {"section3-1", 33, 1, 33, {{886, 33}}},
      {"section4-1", 42, 1, 42, {{821, 42}}},
      {"section4-2", 110, 6, 60, {{819, 24}, {1102, 1}, {1105, 60}}},
      {"section5-1", 254, 2, 188, {{1722, 66}, {1936, 188}}},
      {"section6-1", 257, 2, 192, {{1724, 65}, {1934, 192}}},
      {"section13-2", 55, 4, 30, {{840, 23}, {865, 1}, {868, 1}}},
      {"Unlabeled1", 2965, 15, 865, {{0, 422}, {425, 87}, {514, 46}}},
  };
  for (const GapCase& g : gaps) {
    const int m = take.markerIndex(g.marker);
    ASSERT_GE(m, 0) << g.marker;
    const GapStats s = gapStats(take, m);
    EXPECT_EQ(s.invalid, g.invalid) << g.marker;
    EXPECT_EQ(s.runs, g.runs) << g.marker;
    EXPECT_EQ(s.longest, g.longest) << g.marker;
    EXPECT_EQ(s.firstRuns, g.firstRuns) << g.marker;
  }
  int faceInvalid = 0;
  int faceMarkers = 0;
  for (int m = 0; m < take.markerCount(); ++m) {
    const std::string& name = take.markerNames[static_cast<std::size_t>(m)];
    const int invalid = gapStats(take, m).invalid;
    if (name.rfind("section", 0) == 0) {
      ++faceMarkers;
      faceInvalid += invalid;
    }
    const bool listed =
        std::any_of(gaps.begin(), gaps.end(), [&](const GapCase& g) { return name == g.marker; });
    if (!listed) {
      EXPECT_EQ(invalid, 0) << name << " should be valid in every frame";
    }
  }
  EXPECT_EQ(faceMarkers, 31);
  EXPECT_EQ(faceInvalid, 751);
}

// --- Virtual actors: large float files ----------------------------------------------------

// The marker names of a layout file, in order; a plain scan, enough for this known file.
std::vector<std::string> layoutNames(const fs::path& path) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> names;
  const std::string key = "\"name\": \"";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at)) {
    at += key.size();
    const std::size_t end = text.find('"', at);
    names.push_back(text.substr(at, end - at));
  }
  return names;
}

TEST(VirtualActors, PerformanceReadsQuicklyWithLayoutNames) {
  MARKERLAB_REQUIRE_DATA(data);
  const fs::path folder = data / "virtual-actors" / "A";
  Eigen::MatrixXf residual;
  const auto start = std::chrono::steady_clock::now();
  const Take take = readC3d(folder / "performance.c3d", nullptr, &residual);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(take.markerCount(), 72);
  ASSERT_EQ(take.frameCount(), 1114);
  EXPECT_EQ(take.rateHz, 100.0);
  EXPECT_EQ(take.markerNames, layoutNames(folder / "markers.layout.json"));
  // Generous: sanitizer builds are several times slower than the few ms of a release build.
  EXPECT_LT(seconds, 2.0);
  // The generator writes 7937 (camera mask 0x1F, residual 1) or -1 (gap), nothing else;
  // head markers (the first six) have no gaps.
  for (int f = 0; f < take.frameCount(); ++f)
    for (int m = 0; m < take.markerCount(); ++m) {
      const float w = residual(f, m);
      EXPECT_TRUE(w == 7937.0f || w == -1.0f) << "frame " << f << " point " << m << ": " << w;
      if (m < 6) {
        EXPECT_TRUE(take.valid(f, m));
      }
    }
}

TEST(VirtualActors, CalibrationOfSixMegabytesReadsQuickly) {
  MARKERLAB_REQUIRE_DATA(data);
  const fs::path file = data / "virtual-actors" / "A" / "calibration.c3d";
  const auto start = std::chrono::steady_clock::now();
  const Take take = readC3d(file);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(take.markerCount(), 72);
  EXPECT_EQ(take.frameCount(), 5740);
  EXPECT_LT(seconds, 2.0);
  std::cout << "[ timing   ] " << fs::file_size(file) << "-byte C3D read in " << seconds * 1000.0
            << " ms\n";
}

// --- Damaged files ---------------------------------------------------------------------

class DamagedC3d : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto dir = ::markerlab::test::dataDir();
    if (!dir) GTEST_SKIP() << "shared test data not found";
    good_ = readBytes(*dir / "c3d" / "sample01_Eb015pi.c3d");
    small_ = readBytes(*dir / "c3d" / "sample02_pc_int.c3d");
    ASSERT_EQ(good_.size(), 156672u);
    ASSERT_EQ(small_.size(), 43520u);
  }
  fs::path write(const std::string& name, const Bytes& bytes) {
    const fs::path path = temp_.path() / name;
    writeBytes(path, bytes);
    return path;
  }
  Record parameter(const std::string& group, const std::string& name) {
    const auto r = findIntelParameter(good_, group, name);
    EXPECT_TRUE(r.has_value()) << group << ":" << name;
    return r.value_or(Record{});
  }

  TempDir temp_;
  Bytes good_;   // sample01_Eb015pi: Intel, integer, 26 points, 450 frames
  Bytes small_;  // sample02_pc_int: 85 blocks, so that byte 1 can point past its end
};

TEST_F(DamagedC3d, EmptyFile) {
  const std::string message = expectFileError(write("empty.c3d", {}));
  EXPECT_TRUE(contains(message, "empty")) << message;
}

TEST_F(DamagedC3d, TruncatedInTheHeader) {
  const std::string message =
      expectFileError(write("short.c3d", Bytes(good_.begin(), good_.begin() + 300)));
  EXPECT_TRUE(contains(message, "300 bytes")) << message;
}

TEST_F(DamagedC3d, TruncatedInTheDataSection) {
  Bytes bytes = good_;
  bytes.resize(good_.size() - 20000);
  const std::string message = expectFileError(write("truncated.c3d", bytes));
  // 450 frames of (26 * 4 + 64) int16 = 336 bytes from byte 5120: 131552 bytes are left,
  // 391 whole frames.
  EXPECT_TRUE(contains(message, "frame 391")) << message;
  EXPECT_TRUE(contains(message, "336 bytes")) << message;
}

TEST_F(DamagedC3d, ParameterPointerPastTheEnd) {
  Bytes bytes = small_;
  bytes[0] = 200;
  const std::string message = expectFileError(write("pointer.c3d", bytes));
  EXPECT_TRUE(contains(message, "header byte 1")) << message;
  EXPECT_TRUE(contains(message, "block 200")) << message;
}

TEST_F(DamagedC3d, ParameterPointerToTheHeader) {
  Bytes bytes = good_;
  bytes[0] = 0;
  expectFileError(write("pointer0.c3d", bytes));
}

TEST_F(DamagedC3d, NotAC3dFile) {
  std::string text = "frame,a_X,a_Y,a_Z\n";
  text.resize(2000, 'x');
  const std::string message = expectFileError(write("text.c3d", Bytes(text.begin(), text.end())));
  EXPECT_TRUE(contains(message, "not a C3D file")) << message;
}

TEST_F(DamagedC3d, UnknownProcessor) {
  Bytes bytes = good_;
  bytes[512 + 3] = 90;
  const std::string message = expectFileError(write("processor.c3d", bytes));
  EXPECT_TRUE(contains(message, "parameter block 2 byte 4")) << message;
}

TEST_F(DamagedC3d, RecordOffsetPointingBackToItselfDoesNotHang) {
  Bytes bytes = good_;
  const Record used = parameter("POINT", "USED");
  // The offset counts from the offset field: minus (2 + name length) is the record's start.
  setIntelI16(bytes, used.offsetField, -static_cast<int>(used.offsetField - used.start));
  const std::string message = expectFileError(write("loop.c3d", bytes));
  EXPECT_TRUE(contains(message, "USED")) << message;
}

TEST_F(DamagedC3d, FirstRecordOffsetPointingBackToItselfDoesNotHang) {
  Bytes bytes = good_;
  const std::size_t first = 512 + 4;
  const std::size_t offsetField =
      first + 2 + static_cast<std::size_t>(std::abs(static_cast<std::int8_t>(bytes[first])));
  setIntelI16(bytes, offsetField, -static_cast<int>(offsetField - first));
  expectFileError(write("loop_first.c3d", bytes));
}

TEST_F(DamagedC3d, RecordOffsetPastTheEndFallsBackOnTheRecordContents) {
  // Like the byte-swapped offset in c3d.org's MIPS sample02 files: the record's own lengths
  // still lead to the next record, so nothing is lost.
  Bytes bytes = good_;
  const Record used = parameter("POINT", "USED");
  setIntelI16(bytes, used.offsetField, 32767);
  const Take damaged = readC3d(write("offset.c3d", bytes));
  const Take reference = readC3d(write("reference.c3d", good_));
  EXPECT_EQ(damaged.markerNames, reference.markerNames);
  EXPECT_EQ(damaged.frameCount(), reference.frameCount());
}

TEST_F(DamagedC3d, PointsUsedZero) {
  Bytes bytes = good_;
  setIntelI16(bytes, parameter("POINT", "USED").data, 0);
  const std::string message = expectFileError(write("used0.c3d", bytes));
  EXPECT_TRUE(contains(message, "POINT:USED is 0 but the header says 26")) << message;
}

TEST_F(DamagedC3d, NoPointsAtAll) {
  Bytes bytes = good_;
  setIntelI16(bytes, parameter("POINT", "USED").data, 0);
  setIntelI16(bytes, 2, 0);  // header word 2
  const std::string message = expectFileError(write("nopoints.c3d", bytes));
  EXPECT_TRUE(contains(message, "no 3D points")) << message;
}

TEST_F(DamagedC3d, PointsUsedDisagreesWithHeader) {
  Bytes bytes = good_;
  setIntelI16(bytes, parameter("POINT", "USED").data, 27);
  const std::string message = expectFileError(write("used27.c3d", bytes));
  EXPECT_TRUE(contains(message, "POINT:USED is 27 but the header says 26")) << message;
}

// sample01's header says frames 1..450 (words 4-5), like its POINT:FRAMES; its data start in
// block 11 (word 9 and POINT:DATA_START), and the file has room for 451 frames of 336 bytes
// from there (the last block is padded).
bool sameTake(const Take& a, const Take& b) {
  return a.markerNames == b.markerNames && a.rateHz == b.rateHz &&
         ::markerlab::test::sameBits(a.positionsMm, b.positionsMm);
}

std::string onlyWarning(const C3dInfo& info) {
  EXPECT_EQ(info.warnings.size(), 1u);
  return info.warnings.empty() ? std::string() : info.warnings.front();
}

TEST_F(DamagedC3d, FramesParameterPastTheFileGivesWayToTheHeader) {
  Bytes bytes = good_;
  setIntelI16(bytes, parameter("POINT", "FRAMES").data, 30000);
  C3dInfo info;
  const Take take = readC3d(write("frames.c3d", bytes), &info);
  EXPECT_EQ(take.frameCount(), 450);
  EXPECT_TRUE(sameTake(take, readC3d(write("reference.c3d", good_))));
  const std::string warning = onlyWarning(info);
  for (const char* part : {"frames.c3d: ", "POINT:FRAMES says 30000 frames",
                           "header words 4-5 (frames 1..450) say 450", "room for 451 frames",
                           "read 450 frames (header words 4-5)"})
    EXPECT_TRUE(contains(warning, part)) << part << " in: " << warning;
}

TEST_F(DamagedC3d, HeaderRangePastTheFileGivesWayToTheFramesParameter) {
  Bytes bytes = good_;
  setIntelI16(bytes, 8, 20000);  // header word 5: last frame
  C3dInfo info;
  EXPECT_EQ(readC3d(write("header_frames.c3d", bytes), &info).frameCount(), 450);
  const std::string warning = onlyWarning(info);
  EXPECT_TRUE(contains(warning,
                       "POINT:FRAMES says 450 frames but header words 4-5 (frames "
                       "1..20000) say 20000"))
      << warning;
  EXPECT_TRUE(contains(warning, "read 450 frames (POINT:FRAMES), the one that fits")) << warning;
}

TEST_F(DamagedC3d, OfTwoFrameCountsThatFitTheOneEndingWithTheFileIsTaken) {
  // Header 1..100 against POINT:FRAMES 450: the 450 frames end in the file's last block.
  Bytes bytes = good_;
  setIntelI16(bytes, 8, 100);
  C3dInfo info;
  EXPECT_EQ(readC3d(write("short_header.c3d", bytes), &info).frameCount(), 450);
  std::string warning = onlyWarning(info);
  EXPECT_TRUE(contains(warning,
                       "POINT:FRAMES says 450 frames but header words 4-5 (frames "
                       "1..100) say 100"))
      << warning;
  EXPECT_TRUE(contains(warning, "read 450 frames (POINT:FRAMES), both fit")) << warning;
  // POINT:FRAMES 100 against the header's 1..450: now the header's count ends with the file.
  bytes = good_;
  setIntelI16(bytes, parameter("POINT", "FRAMES").data, 100);
  EXPECT_TRUE(sameTake(readC3d(write("short_parameter.c3d", bytes), &info),
                       readC3d(write("reference.c3d", good_))));
  warning = onlyWarning(info);
  EXPECT_TRUE(contains(warning,
                       "POINT:FRAMES says 100 frames but header words 4-5 (frames "
                       "1..450) say 450"))
      << warning;
  EXPECT_TRUE(contains(warning,
                       "read 450 frames (header words 4-5), the one whose frames end "
                       "with the file"))
      << warning;
}

TEST_F(DamagedC3d, FrameCountsThatAgreeGiveNoWarning) {
  C3dInfo info;
  EXPECT_EQ(readC3d(write("sound.c3d", good_), &info).frameCount(), 450);
  EXPECT_TRUE(info.warnings.empty()) << info.warnings.front();
}

TEST_F(DamagedC3d, FrameCountsThatBothExceedTheFileAreRefusedNamingBoth) {
  Bytes bytes = good_;
  setIntelI16(bytes, parameter("POINT", "FRAMES").data, 30000);
  setIntelI16(bytes, 8, 20000);
  const std::string message = expectFileError(write("frames.c3d", bytes));
  for (const char* part : {"30000 frames (POINT:FRAMES)", "336 bytes", "room for 451 frames",
                           "header words 4-5 (frames 1..20000) say 20000", "neither fits"})
    EXPECT_TRUE(contains(message, part)) << part << " in: " << message;
}

TEST_F(DamagedC3d, TrialFieldsAreHonouredWhenLarger) {
  // performance.c3d (Intel) has TRIAL:ACTUAL_START_FIELD 1 and ACTUAL_END_FIELD 1114.
  Bytes bytes =
      readBytes(*::markerlab::test::dataDir() / "virtual-actors" / "A" / "performance.c3d");
  const auto frames = findIntelParameter(bytes, "POINT", "FRAMES");
  const auto end = findIntelParameter(bytes, "TRIAL", "ACTUAL_END_FIELD");
  ASSERT_TRUE(frames && end);
  setIntelI16(bytes, frames->data, 100);
  C3dInfo info;
  EXPECT_EQ(readC3d(write("trial.c3d", bytes), &info).frameCount(), 1114);
  EXPECT_EQ(info.lastFrame, 1114);
  // Four billion frames (both words 0xFFFF) must be refused before anything is allocated.
  setIntelI16(bytes, end->data, 0xFFFF);
  setIntelI16(bytes, end->data + 2, 0xFFFF);
  const std::string message = expectFileError(write("trial_huge.c3d", bytes));
  EXPECT_TRUE(contains(message, "4294967295")) << message;
}

TEST_F(DamagedC3d, DataStartPastTheEndGivesWayToTheHeader) {
  Bytes bytes = good_;
  setIntelI16(bytes, parameter("POINT", "DATA_START").data, 5000);
  C3dInfo info;
  const Take take = readC3d(write("datastart.c3d", bytes), &info);
  EXPECT_TRUE(sameTake(take, readC3d(write("reference.c3d", good_))));
  EXPECT_EQ(info.dataStartBlock, 11);
  const std::string warning = onlyWarning(info);
  for (const char* part :
       {"datastart.c3d: ", "(POINT:DATA_START)", "POINT:DATA_START is 5000 and header word 9 is 11",
        "from block 11 (header word 9)", "306 blocks"})
    EXPECT_TRUE(contains(warning, part)) << part << " in: " << warning;
}

TEST_F(DamagedC3d, DataStartZeroGivesWayToTheHeader) {
  Bytes bytes = good_;
  setIntelI16(bytes, parameter("POINT", "DATA_START").data, 0);
  C3dInfo info;
  EXPECT_TRUE(sameTake(readC3d(write("datastart0.c3d", bytes), &info),
                       readC3d(write("reference.c3d", good_))));
  EXPECT_TRUE(contains(onlyWarning(info), "POINT:DATA_START is 0 and header word 9 is 11"))
      << onlyWarning(info);
}

TEST_F(DamagedC3d, DataStartsThatAreBothOutsideTheFileAreRefusedNamingBoth) {
  for (const int parameterValue : {0, 5000}) {
    Bytes bytes = good_;
    setIntelI16(bytes, parameter("POINT", "DATA_START").data, parameterValue);
    setIntelI16(bytes, 16, 4000);  // header word 9
    const std::string message = expectFileError(write("datastart.c3d", bytes));
    EXPECT_TRUE(contains(message, "POINT:DATA_START is " + std::to_string(parameterValue) +
                                      " and header word 9 is 4000"))
        << message;
    EXPECT_TRUE(contains(message, "in neither")) << message;
  }
}

TEST_F(DamagedC3d, HeaderDataStartInsideTheParametersIsNoFallback) {
  // Header word 9 = 2 is the parameter section itself: no data to fall back on.
  Bytes bytes = good_;
  setIntelI16(bytes, parameter("POINT", "DATA_START").data, 0);
  setIntelI16(bytes, 16, 2);
  const std::string message = expectFileError(write("datastart.c3d", bytes));
  EXPECT_TRUE(contains(message, "POINT:DATA_START is 0 and header word 9 is 2")) << message;
}

TEST_F(DamagedC3d, DuplicateLabel) {
  Bytes bytes = good_;
  const Record labels = parameter("POINT", "LABELS");
  ASSERT_EQ(labels.dims.size(), 2u);
  const auto width = static_cast<std::size_t>(labels.dims[0]);
  // Point 3 gets the label of point 0.
  std::memcpy(&bytes[labels.data + 3 * width], &bytes[labels.data], width);
  const std::string message = expectFileError(write("duplicate.c3d", bytes));
  EXPECT_TRUE(contains(message, "'RFT1'")) << message;
}

TEST_F(DamagedC3d, DuplicateAmongUnusedLabelsIsFine) {
  Bytes bytes = good_;
  const Record labels = parameter("POINT", "LABELS");
  const auto width = static_cast<std::size_t>(labels.dims[0]);
  // Labels 26..47 name no stored point.
  std::memcpy(&bytes[labels.data + 40 * width], &bytes[labels.data], width);
  EXPECT_EQ(readC3d(write("unused_duplicate.c3d", bytes)).markerCount(), 26);
}

TEST_F(DamagedC3d, UnitsAreConvertedToMillimetres) {
  const Take mm = readC3d(write("mm.c3d", good_));
  const Record units = parameter("POINT", "UNITS");
  for (const auto& [text, factor] :
       {std::pair<std::string, double>{"m   ", 1000.0}, {"cm  ", 10.0}}) {
    Bytes bytes = good_;
    std::memcpy(&bytes[units.data], text.data(), 4);
    C3dInfo info;
    const Take converted = readC3d(write("units.c3d", bytes), &info);
    EXPECT_EQ(info.units, text.substr(0, text.find(' ')));
    const Eigen::Vector3d expected = mm.position(0, 0) * factor;
    EXPECT_NEAR((converted.position(0, 0) - expected).norm(), 0.0, 1e-9) << text;
  }
}

TEST_F(DamagedC3d, UnitsInAnyCaseWithBlanksAroundThem) {
  using namespace std::string_literals;  // "\0" inside a literal
  const Take mm = readC3d(write("mm.c3d", good_));
  const Record units = parameter("POINT", "UNITS");
  ASSERT_EQ(units.dims, std::vector<int>{4});
  const std::pair<std::string, double> accepted[] = {
      {"MM  ", 1.0},    {" mm ", 1.0},     {"Cm\0\0"s, 10.0}, {"  CM", 10.0},
      {"M   ", 1000.0}, {"\tm  ", 1000.0}, {"    ", 1.0},     {std::string(4, '\0'), 1.0}};
  for (const auto& [text, factor] : accepted) {
    Bytes bytes = good_;
    std::memcpy(&bytes[units.data], text.data(), 4);
    C3dInfo info;
    const Take take = readC3d(write("units.c3d", bytes), &info);
    std::string trimmed = text;
    std::erase_if(trimmed, [](char c) { return c == ' ' || c == '\t' || c == '\0'; });
    EXPECT_EQ(info.units, trimmed);
    // sample01 point 0, frame 0: (248.58, 226.83, 37.42) in the file's units.
    EXPECT_NEAR(take.position(0, 0).x(), 248.58 * factor, 0.005 * factor) << "'" << text << "'";
    EXPECT_NEAR((take.position(0, 0) - mm.position(0, 0) * factor).norm(), 0.0, 1e-9);
  }
}

TEST_F(DamagedC3d, MissingUnitsAreMillimetres) {
  // Renamed, the parameter is not there: the spec's default, mm.
  Bytes bytes = good_;
  const Record units = parameter("POINT", "UNITS");
  ASSERT_EQ(bytes[units.start + 2 + 4], 'S');
  bytes[units.start + 2 + 4] = 'X';  // UNITS -> UNITX
  C3dInfo info;
  const Take take = readC3d(write("nounits.c3d", bytes), &info);
  EXPECT_EQ(info.units, "");
  EXPECT_NEAR(take.position(0, 0).x(), 248.58, 0.005);
}

TEST_F(DamagedC3d, UnknownUnitsAreAnErrorNamingTheUnit) {
  using namespace std::string_literals;
  const Record units = parameter("POINT", "UNITS");
  for (const std::string& text : {"in  "s, "ft  "s, "km  "s, "mmm "s, "um  "s, "m m "s, "MM.\0"s}) {
    Bytes bytes = good_;
    std::memcpy(&bytes[units.data], text.data(), 4);
    const std::string message = expectFileError(write("inches.c3d", bytes));
    std::string shown = text;
    while (!shown.empty() && (shown.back() == ' ' || shown.back() == '\0')) shown.pop_back();
    EXPECT_TRUE(contains(message, "POINT:UNITS is '" + shown + "'")) << message;
    EXPECT_TRUE(contains(message, "expected mm, cm or m")) << message;
    EXPECT_TRUE(contains(message, "(POINT:UNITS)")) << message;  // the parameter's place
  }
  // Unprintable bytes are shown, not written raw into the message.
  Bytes bytes = good_;
  const unsigned char odd[4] = {'m', 0x01, 0xFF, ' '};
  std::memcpy(&bytes[units.data], odd, 4);
  const std::string message = expectFileError(write("odd.c3d", bytes));
  EXPECT_TRUE(contains(message, "POINT:UNITS is 'm\\x01\\xFF'")) << message;
}

TEST_F(DamagedC3d, UnitsThatAreNotTextAreAnError) {
  // int16 [2]: the same 4 bytes, so the rest of the parameter section is unchanged.
  Bytes bytes = good_;
  const Record units = parameter("POINT", "UNITS");
  bytes[units.offsetField + 2] = 2;
  bytes[units.offsetField + 4] = 2;
  const std::string message = expectFileError(write("numeric_units.c3d", bytes));
  EXPECT_TRUE(contains(message, "POINT:UNITS is not text (type 2")) << message;
}

TEST_F(DamagedC3d, EveryHeaderFieldOutOfRangeIsRefusedNamingIt) {
  // The header fields the reader falls back on when a parameter is missing (here renamed), set
  // out of range one at a time: each is refused with a message naming the header word.
  const auto hide = [&](Bytes& bytes, const std::string& name) {
    const Record r = parameter("POINT", name);
    bytes[r.offsetField - 1] = 'Q';  // the last letter: POINT:FRAMES -> POINT:FRAMEQ
  };
  const auto setFloat = [](Bytes& bytes, std::size_t at, float value) {
    std::memcpy(&bytes[at], &value, 4);  // Intel file on a little-endian host
  };
  struct Case {
    const char* what;
    std::function<void(Bytes&)> damage;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {"word 2: points",
       [&](Bytes& b) { setIntelI16(b, 2, 32767); },
       {"POINT:USED is 26 but the header says 32767 (header word 2)"}},
      {"word 3: analog samples",
       [&](Bytes& b) { setIntelI16(b, 4, 32767); },
       {"32767 analog samples", "truncated, or a wrong frame count?"}},
      {"words 4-5: last frame before the first",
       [&](Bytes& b) {
         hide(b, "FRAMES");
         setIntelI16(b, 6, 10);
         setIntelI16(b, 8, 5);
       },
       {"header words 4-5", "no frames", "10..5"}},
      {"words 4-5: far more frames than the file",
       [&](Bytes& b) {
         hide(b, "FRAMES");
         setIntelI16(b, 6, 1);
         setIntelI16(b, 8, 30000);
       },
       {"30000 frames (header words 4-5)"}},
      {"words 7-8: scale 0",
       [&](Bytes& b) {
         hide(b, "SCALE");
         setFloat(b, 12, 0.0f);
       },
       {"header words 7-8", "expected a non-zero scale"}},
      {"words 7-8: scale NaN",
       [&](Bytes& b) {
         hide(b, "SCALE");
         setFloat(b, 12, std::nanf(""));
       },
       {"header words 7-8", "expected a non-zero scale"}},
      {"word 9: data start 0",
       [&](Bytes& b) {
         hide(b, "DATA_START");
         setIntelI16(b, 16, 0);
       },
       {"header word 9", "block 0"}},
      {"word 9: data start past the end",
       [&](Bytes& b) {
         hide(b, "DATA_START");
         setIntelI16(b, 16, 30000);
       },
       {"header word 9", "block 30000, past the end of the file (306 blocks)"}},
      {"words 11-12: rate -50",
       [&](Bytes& b) {
         hide(b, "RATE");
         setFloat(b, 20, -50.0f);
       },
       {"header words 11-12", "expected a positive rate"}},
      {"words 11-12: rate infinite",
       [&](Bytes& b) {
         hide(b, "RATE");
         setFloat(b, 20, std::numeric_limits<float>::infinity());
       },
       {"header words 11-12", "expected a positive rate"}},
  };
  for (const Case& c : cases) {
    Bytes bytes = good_;
    c.damage(bytes);
    const std::string message = expectFileError(write("header.c3d", bytes));
    for (const std::string& part : c.expected)
      EXPECT_TRUE(contains(message, part)) << c.what << ": " << message;
  }
}

TEST_F(DamagedC3d, UppercaseExtensionThroughReadTake) {
  const Take take = readTake(write("UPPER.C3D", good_));
  EXPECT_EQ(take.markerCount(), 26);
}

TEST_F(DamagedC3d, AbsurdFloatValuesInCountParameters) {
  // A count stored as a float can be NaN, infinite or huge: it must be range-checked before
  // it becomes an int (the sanitizer build would flag the overflow).
  const float absurd[] = {std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity(), -1.0f, 1e30f, 2.5f};
  for (const char* name : {"USED", "FRAMES", "DATA_START", "SCALE", "RATE"})
    for (const float value : absurd) {
      Bytes bytes = good_;
      const Record r = parameter("POINT", name);
      bytes[r.offsetField + 2] = 4;  // type float
      std::memcpy(&bytes[r.data], &value, 4);
      const fs::path path = write("absurd.c3d", bytes);
      try {
        const Take take = readC3d(path);
        EXPECT_EQ(take.markerCount(), 26) << name << " = " << value;
      } catch (const FileError& e) {
        EXPECT_TRUE(contains(e.what(), "absurd.c3d")) << e.what();
      }
    }
}

TEST_F(DamagedC3d, RandomDamageToHeaderAndParametersNeverCrashes) {
  // Whatever a corrupted header or parameter section says, the reader returns a take or
  // throws FileError: sizes are checked against the file before anything is allocated or
  // read. Run under the sanitizers this also proves every read stays in the buffer.
  std::mt19937 random(20240611);
  const std::size_t parameterEnd = 10 * 512;  // header and parameter blocks of sample01
  std::uniform_int_distribution<std::size_t> where(0, parameterEnd - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> howMany(1, 8);
  int read = 0;
  int rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Bytes bytes = good_;
    for (int k = howMany(random); k > 0; --k)
      bytes[where(random)] = static_cast<unsigned char>(byte(random));
    const fs::path path = write("random.c3d", bytes);
    try {
      const Take take = readC3d(path);
      EXPECT_GT(take.markerCount(), 0);
      ++read;
    } catch (const FileError& e) {
      EXPECT_TRUE(contains(e.what(), "random.c3d")) << e.what();
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": expected FileError, got " << e.what();
    }
  }
  EXPECT_EQ(read + rejected, 300);
  std::cout << "[ damage   ] " << read << " damaged files read, " << rejected << " refused\n";
}

TEST(C3dReader, MissingFile) {
  try {
    readC3d("/no/such/folder/take.c3d");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_TRUE(contains(e.what(), "take.c3d: no such file")) << e.what();
  }
}

}  // namespace
