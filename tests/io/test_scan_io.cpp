#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/file_error.h"
#include "io/scan_io.h"
#include "temp_folder.h"
#include "test_data.h"

using namespace markerlab;
namespace fs = std::filesystem;

namespace {

class ScanIo : public test::TempFolderTest {};

std::string errorOf(const fs::path& path) {
  try {
    readScan(path);
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    return e.what();
  }
  ADD_FAILURE() << "no FileError for " << path;
  return "";
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

struct ObjText {
  std::vector<std::array<double, 3>> v;
  std::vector<std::vector<int>> f;  // 0-based
};

// Deliberately naive (istringstream), independent of the parser under test.
ObjText parseByHand(const fs::path& path) {
  ObjText obj;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "v") {
      std::array<double, 3> p{};
      s >> p[0] >> p[1] >> p[2];
      obj.v.push_back(p);
    } else if (key == "f") {
      std::vector<int> face;
      for (int i; s >> i;) face.push_back(i - 1);
      obj.f.push_back(face);
    }
  }
  return obj;
}

// Four vertices, a quad and a triangle: small enough to write by hand in every format.
const double kPoints[5][3] = {
    {0.0, 0.0, 0.0}, {10.5, 0.0, 0.0}, {10.5, 20.25, 0.0}, {0.0, 20.25, -3.125}, {5.0, 30.0, 1.5}};

void expectSmallMesh(const ScanMesh& m) {
  ASSERT_EQ(m.vertices.rows(), 5);
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.vertices(i, k), kPoints[i][k]) << i << "," << k;
  ASSERT_EQ(m.triangles.rows(), 3);
  EXPECT_EQ(m.triangles.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(m.triangles.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(m.triangles.row(2), Eigen::RowVector3i(3, 2, 4));
}

template <class T>
void putLittleEndian(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));  // the test machines are little-endian x86/ARM
}

std::string plyHeader(const char* format, int vertices, int faces, const char* type = "float") {
  std::ostringstream h;
  h << "ply\nformat " << format << " 1.0\ncomment written by hand\n"
    << "element vertex " << vertices << "\nproperty " << type << " x\nproperty " << type
    << " y\nproperty " << type << " z\nelement face " << faces
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  return h.str();
}

}  // namespace

TEST_F(ScanIo, IctNeutralHasTheDocumentedTopology) {
  MARKERLAB_REQUIRE_DATA(data);
  const ScanMesh m = readScan(data / "ict-face" / "neutral.obj");
  EXPECT_EQ(m.vertices.rows(), 11248);
  EXPECT_EQ(m.triangles.rows(), 2 * 11144);  // every polygon is a quad
  EXPECT_GE(m.triangles.minCoeff(), 0);
  EXPECT_LT(m.triangles.maxCoeff(), 11248);
}

TEST_F(ScanIo, IctNeutralKeepsTheOrderOfTheVLines) {
  MARKERLAB_REQUIRE_DATA(data);
  const fs::path file = data / "ict-face" / "neutral.obj";
  const ScanMesh m = readScan(file);
  // Values copied from the file: first, last, and both sides of the face / head-neck seam.
  EXPECT_EQ(m.vertices.row(0), Eigen::RowVector3d(0, -24.825, 118.387));
  EXPECT_EQ(m.vertices.row(1), Eigen::RowVector3d(0, -21.239, 116.251));
  EXPECT_EQ(m.vertices.row(9408), Eigen::RowVector3d(41.177, -154.276, 29.373));
  EXPECT_EQ(m.vertices.row(9409), Eigen::RowVector3d(-63.482, -15.486, 5.09));
  EXPECT_EQ(m.vertices.row(11247), Eigen::RowVector3d(16.673, -147.365, -92.322));

  const ObjText obj = parseByHand(file);
  ASSERT_EQ(obj.v.size(), 11248u);
  for (std::size_t i = 0; i < obj.v.size(); ++i)
    ASSERT_EQ(m.vertices.row(static_cast<Eigen::Index>(i)),
              Eigen::RowVector3d(obj.v[i][0], obj.v[i][1], obj.v[i][2]))
        << "vertex " << i;
  // Fan triangulation of `f a b c d` is (a b c), (a c d), face after face.
  ASSERT_EQ(obj.f.size(), 11144u);
  for (std::size_t f = 0; f < obj.f.size(); ++f) {
    const auto& q = obj.f[f];
    ASSERT_EQ(q.size(), 4u);
    const auto t = static_cast<Eigen::Index>(2 * f);
    ASSERT_EQ(m.triangles.row(t), Eigen::RowVector3i(q[0], q[1], q[2])) << "face " << f;
    ASSERT_EQ(m.triangles.row(t + 1), Eigen::RowVector3i(q[0], q[2], q[3])) << "face " << f;
  }
}

TEST_F(ScanIo, IctNoseTipIsWhereTheReadmeSays) {
  MARKERLAB_REQUIRE_DATA(data);
  const ScanMesh m = readScan(data / "ict-face" / "neutral.obj");
  Eigen::Index tip = 0;
  m.vertices.col(2).maxCoeff(&tip);
  EXPECT_NEAR(m.vertices(tip, 0), 0.0, 0.5);
  EXPECT_NEAR(m.vertices(tip, 1), 1.0, 1.0);
  EXPECT_NEAR(m.vertices(tip, 2), 131.0, 1.0);
}

TEST_F(ScanIo, IctJawOpenIsParallelToTheNeutral) {
  MARKERLAB_REQUIRE_DATA(data);
  const ScanMesh neutral = readScan(data / "ict-face" / "neutral.obj");
  const ScanMesh jaw = readScan(data / "ict-face" / "jawOpen.obj");
  ASSERT_EQ(jaw.vertices.rows(), neutral.vertices.rows());
  EXPECT_EQ(jaw.triangles, neutral.triangles);
  const Eigen::VectorXd moved = (jaw.vertices - neutral.vertices).rowwise().norm();
  Eigen::Index most = 0;
  moved.maxCoeff(&most);
  EXPECT_EQ(most, 964);  // README table: jawOpen, max 41.99 mm at vertex 964
  EXPECT_NEAR(moved(964), 41.99, 0.01);
}

TEST_F(ScanIo, ReadsAllIctScansQuicklyAndTheyShareTopology) {
  MARKERLAB_REQUIRE_DATA(data);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(data / "ict-face"))
    if (e.path().extension() == ".obj") files.push_back(e.path());
  ASSERT_EQ(files.size(), 48u);
  const ScanMesh neutral = readScan(data / "ict-face" / "neutral.obj");
  const auto start = std::chrono::steady_clock::now();
  std::vector<ScanMesh> meshes;
  for (const fs::path& f : files) meshes.push_back(readScan(f));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_EQ(meshes[i].vertices.rows(), 11248) << files[i];
    EXPECT_EQ(meshes[i].triangles, neutral.triangles) << files[i];
  }
  RecordProperty("seconds", std::to_string(seconds));
  std::cout << "[ timing   ] 48 ICT OBJ files read in " << seconds << " s\n";
#if !defined(__SANITIZE_ADDRESS__) && defined(NDEBUG)
  EXPECT_LT(seconds, 2.0);
#endif
}

TEST_F(ScanIo, ObjWithTexturesNormalsCommentsAndCrLf) {
  const fs::path p = write("extras.obj",
                           "# exported\r\nmtllib head.mtl\r\no head\r\n"
                           "v 0 0 0\r\nv 10.5 0 0 1.0\r\nv +10.5 20.25 0 0.5 0.5 0.5\r\n"
                           "v 0 20.25 -3.125\r\n\tv 5 30 1.5\r\n"
                           "vt 0 0\r\nvt 1 0\r\nvn 0 0 1\r\ng skin\r\nusemtl skin\r\ns 1\r\n"
                           "f 1/1/1 2/2/1 3/1/1 4/2/1\r\nf -2//1 -3//1 -1//1\r\nl 1 2\r\n");
  expectSmallMesh(readScan(p));
}

TEST_F(ScanIo, ObjFacesMayReferToVerticesDefinedLater) {
  const fs::path p = write("forward.obj",
                           "f 1 2 3 4\nf 4 3 5\nv 0 0 0\nv 10.5 0 0\nv 10.5 20.25 0\n"
                           "v 0 20.25 -3.125\nv 5 30 1.5\n");
  expectSmallMesh(readScan(p));
}

TEST_F(ScanIo, ObjPointCloudHasNoTriangles) {
  const ScanMesh m = readScan(write("cloud.obj", "v 1 2 3\nv 4 5 6\n"));
  EXPECT_EQ(m.vertices.rows(), 2);
  EXPECT_EQ(m.triangles.rows(), 0);
}

TEST_F(ScanIo, DegenerateFanTrianglesAreDropped) {
  // OpenMesh would split such faces onto new vertices; the vertex count must not change.
  const ScanMesh m = readScan(write("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2 3\n"));
  EXPECT_EQ(m.vertices.rows(), 3);
  ASSERT_EQ(m.triangles.rows(), 1);
  EXPECT_EQ(m.triangles.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST_F(ScanIo, NonManifoldObjKeepsItsVertices) {
  // Three triangles on one edge: a halfedge mesh cannot hold it; a scan can.
  const ScanMesh m = readScan(write("fin.obj",
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
                                    "f 1 2 3\nf 1 2 4\nf 1 2 5\n"));
  EXPECT_EQ(m.vertices.rows(), 5);
  EXPECT_EQ(m.triangles.rows(), 3);
  EXPECT_EQ(m.triangles.row(2), Eigen::RowVector3i(0, 1, 4));
}

TEST_F(ScanIo, AsciiPlyReadsTheSameVertices) {
  std::string ply = plyHeader("ascii", 5, 2);
  for (const auto& p : kPoints)
    ply += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  ply += "4 0 1 2 3\n3 3 2 4\n";
  expectSmallMesh(readScan(write("small.ply", ply)));
}

TEST_F(ScanIo, BinaryPlyReadsTheSameVertices) {
  for (const char* type : {"float", "double"}) {
    std::string ply = plyHeader("binary_little_endian", 5, 2, type);
    for (const auto& p : kPoints)
      for (double c : p) {
        if (std::string(type) == "float")
          putLittleEndian(ply, static_cast<float>(c));
        else
          putLittleEndian(ply, c);
      }
    for (const std::vector<int>& face : {std::vector<int>{0, 1, 2, 3}, std::vector<int>{3, 2, 4}}) {
      putLittleEndian(ply, static_cast<std::uint8_t>(face.size()));
      for (int i : face) putLittleEndian(ply, static_cast<std::int32_t>(i));
    }
    SCOPED_TRACE(type);
    expectSmallMesh(readScan(write(std::string("small_") + type + ".PLY", ply)));
  }
}

TEST_F(ScanIo, NonManifoldPlyKeepsItsVertices) {
  const ScanMesh m = readScan(
      write("fin.ply", plyHeader("ascii", 5, 3) +
                           "0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 0 1 4\n"));
  EXPECT_EQ(m.vertices.rows(), 5);
  EXPECT_EQ(m.triangles.rows(), 3);
}

TEST_F(ScanIo, IctNeutralAsBinaryPlyKeepsItsOrder) {
  MARKERLAB_REQUIRE_DATA(data);
  const ScanMesh obj = readScan(data / "ict-face" / "neutral.obj");
  const auto n = static_cast<int>(obj.vertices.rows());
  const auto t = static_cast<int>(obj.triangles.rows());
  std::string ply = plyHeader("binary_little_endian", n, t);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) putLittleEndian(ply, static_cast<float>(obj.vertices(i, k)));
  for (int f = 0; f < t; ++f) {
    putLittleEndian(ply, std::uint8_t{3});
    for (int k = 0; k < 3; ++k)
      putLittleEndian(ply, static_cast<std::int32_t>(obj.triangles(f, k)));
  }
  const ScanMesh m = readScan(write("neutral.ply", ply));
  ASSERT_EQ(m.vertices.rows(), n);
  // OpenMesh keeps single precision: about 1e-5 mm at 150 mm.
  EXPECT_LT((m.vertices - obj.vertices).cwiseAbs().maxCoeff(), 2e-5);
  EXPECT_EQ(m.triangles, obj.triangles);
}

TEST_F(ScanIo, OffReadsTheSameVertices) {
  std::string off = "OFF\n5 2 0\n";
  for (const auto& p : kPoints)
    off += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  off += "4 0 1 2 3\n3 3 2 4\n";
  expectSmallMesh(readScan(write("small.off", off)));
}

TEST_F(ScanIo, StlMergesSharedCornersInOrderOfFirstAppearance) {
  // STL has no vertex list: every triangle repeats its corners.
  const int tris[3][3] = {{0, 1, 2}, {0, 2, 3}, {3, 2, 4}};
  std::string ascii = "solid small\n";
  std::string binary(80, ' ');
  putLittleEndian(binary, std::uint32_t{3});
  for (const auto& tri : tris) {
    ascii += "facet normal 0 0 1\nouter loop\n";
    for (int k = 0; k < 3; ++k) putLittleEndian(binary, 0.0f);
    for (int i : tri) {
      ascii += "vertex " + std::to_string(kPoints[i][0]) + " " + std::to_string(kPoints[i][1]) +
               " " + std::to_string(kPoints[i][2]) + "\n";
      for (double c : kPoints[i]) putLittleEndian(binary, static_cast<float>(c));
    }
    ascii += "endloop\nendfacet\n";
    putLittleEndian(binary, std::uint16_t{0});
  }
  ascii += "endsolid small\n";
  // Corner order of first appearance happens to be 0..4 here, so the mesh matches exactly.
  {
    SCOPED_TRACE("ascii");
    expectSmallMesh(readScan(write("small_ascii.stl", ascii)));
  }
  {
    SCOPED_TRACE("binary");
    expectSmallMesh(readScan(write("small_binary.stl", binary)));
  }
}

TEST_F(ScanIo, WriteObjThenReadScanRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-200.0, 200.0);
  VertexMatrix v(200, 3);
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    for (int k = 0; k < 3; ++k) v(i, k) = coord(rng);
  v.row(0) << 0.0, -0.0, 1e-9;  // zero, negative zero and below the written precision
  TriangleMatrix t(150, 3);     // distinct corners: degenerate triangles would be dropped
  for (int f = 0; f < 150; ++f) t.row(f) << f, (f + 37) % 200, (f + 101) % 200;
  const fs::path p = dir_ / "round.obj";
  writeObj(p, v, t);
  const ScanMesh m = readScan(p);
  ASSERT_EQ(m.vertices.rows(), v.rows());
  EXPECT_LE((m.vertices - v).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(m.triangles, t);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);  // no temporary left behind
}

TEST_F(ScanIo, WriteObjOfTheIctNeutralIsExact) {
  MARKERLAB_REQUIRE_DATA(data);
  const ScanMesh original = readScan(data / "ict-face" / "neutral.obj");
  const fs::path p = dir_ / "neutral.obj";
  writeObj(p, original.vertices, original.triangles);
  const ScanMesh copy = readScan(p);
  EXPECT_EQ(copy.vertices, original.vertices);  // 3-decimal input survives 6-decimal output
  EXPECT_EQ(copy.triangles, original.triangles);
  std::ifstream in(p);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "v 0 -24.825 118.387");
}

TEST_F(ScanIo, WriteObjRefusesWhatCannotBeRead) {
  VertexMatrix v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  TriangleMatrix bad(1, 3);
  bad << 0, 1, 3;
  EXPECT_THROW(writeObj(dir_ / "bad.obj", v, bad), FileError);
  VertexMatrix nan = v;
  nan(1, 1) = std::nan("");
  EXPECT_THROW(writeObj(dir_ / "nan.obj", nan, TriangleMatrix(0, 3)), FileError);
  EXPECT_FALSE(fs::exists(dir_ / "bad.obj"));
}

TEST_F(ScanIo, MissingFileSaysSo) {
  const std::string msg = errorOf(dir_ / "absent.obj");
  EXPECT_TRUE(contains(msg, "absent.obj"));
  EXPECT_TRUE(contains(msg, "no such file"));
  EXPECT_TRUE(contains(errorOf(dir_ / "absent.ply"), "no such file"));
}

TEST_F(ScanIo, UnsupportedExtensionNamesTheFormats) {
  const std::string msg = errorOf(write("head.fbx", "whatever"));
  EXPECT_TRUE(contains(msg, "head.fbx"));
  EXPECT_TRUE(contains(msg, ".obj, .ply, .off or .stl"));
}

TEST_F(ScanIo, FolderIsNotAScan) {
  fs::create_directories(dir_ / "folder.obj");
  EXPECT_TRUE(contains(errorOf(dir_ / "folder.obj"), "folder"));
}

TEST_F(ScanIo, UnreadableFileIsAnError) {
  const fs::path p = write("locked.obj", "v 0 0 0\n");
  fs::permissions(p, fs::perms::none);
  if (std::ifstream(p)) GTEST_SKIP() << "running with permission to read anything (root?)";
  EXPECT_TRUE(contains(errorOf(p), "cannot open"));
}

TEST_F(ScanIo, FileWithoutVerticesIsAnError) {
  EXPECT_TRUE(contains(errorOf(write("empty.obj", "")), "no vertices"));
  EXPECT_TRUE(contains(errorOf(write("comments.obj", "# nothing\ng none\n")), "no vertices"));
  EXPECT_TRUE(contains(errorOf(write("empty.off", "OFF\n0 0 0\n")), "no vertices"));
  EXPECT_TRUE(contains(errorOf(write("empty.ply", plyHeader("ascii", 0, 0))), "no vertices"));
}

TEST_F(ScanIo, MalformedVLineNamesTheLine) {
  const std::string msg = errorOf(write("bad_v.obj", "v 0 0 0\n# ok\nv 1 x 0\nv 0 1 0\n"));
  EXPECT_TRUE(contains(msg, "bad_v.obj: line 3:"));
  EXPECT_TRUE(contains(msg, "'x'"));
  EXPECT_TRUE(contains(errorOf(write("short_v.obj", "v 0 0 0\nv 1 2\n")), "line 2:"));
  EXPECT_TRUE(contains(errorOf(write("nan_v.obj", "v 0 nan 0\n")), "line 1:"));
  EXPECT_TRUE(contains(errorOf(write("glued_v.obj", "v 0 0 0.5.5\n")), "line 1:"));
}

TEST_F(ScanIo, FaceIndexOutOfRangeNamesTheLine) {
  const std::string msg =
      errorOf(write("bad_f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n"));
  EXPECT_TRUE(contains(msg, "bad_f.obj: line 5:"));
  EXPECT_TRUE(contains(msg, "out of range"));
  EXPECT_TRUE(
      contains(errorOf(write("zero_f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")), "line 4:"));
  EXPECT_TRUE(
      contains(errorOf(write("rel_f.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n")), "line 3:"));
  EXPECT_TRUE(contains(errorOf(write("word_f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 three\n")),
                       "line 4:"));
  EXPECT_TRUE(contains(errorOf(write("two_f.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n")), "line 3:"));
}

TEST_F(ScanIo, BadOpenMeshFilesAreFileErrorsWithoutConsoleNoise) {
  ::testing::internal::CaptureStderr();
  const std::string range =
      errorOf(write("range.ply", plyHeader("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"));
  const std::string notPly = errorOf(write("text.ply", "this is not a ply file\n"));
  const std::string truncated = errorOf(write("cut.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n"));
  const std::string badStl = errorOf(write("bad.stl", "solid x\nendsolid x\n"));
  const std::string garbage =
      errorOf(write("garbage.ply", plyHeader("ascii", 3, 1) + "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"));
  const std::string badFace =
      errorOf(write("face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 x\n"));
  std::string cutBinary = plyHeader("binary_little_endian", 3, 1);
  for (int i = 0; i < 7; ++i) putLittleEndian(cutBinary, 1.0f);
  const std::string binary = errorOf(write("cut.ply", cutBinary));
  const std::string noise = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(contains(garbage, "garbage.ply: vertex 1: expected a number, found 'x'")) << garbage;
  EXPECT_TRUE(contains(badFace, "face.off: line 6: face 0: 'x' is not a vertex index below 3"))
      << badFace;
  EXPECT_TRUE(contains(binary, "cut.ply"));
  EXPECT_TRUE(contains(range, "range.ply: face 0: vertex index 7 out of range"));
  EXPECT_TRUE(contains(notPly, "text.ply"));
  EXPECT_TRUE(contains(truncated, "cut.off"));
  EXPECT_TRUE(contains(badStl, "no vertices"));
  EXPECT_EQ(noise, "");
}

namespace {

// A damaged file and the start of what readScan says of it, after the file's path.
struct Refusal {
  const char* file;
  std::string text;
  const char* message;
};

void expectRefused(const fs::path& dir, const std::vector<Refusal>& refusals) {
  for (const Refusal& r : refusals) {
    const fs::path path = dir / r.file;
    std::ofstream(path, std::ios::binary) << r.text;
    const std::string e = errorOf(path);
    EXPECT_TRUE(contains(e, path.string() + ": " + r.message)) << e;
  }
}

}  // namespace

// OpenMesh's PLY reader trusts the header: a property before any element made it write
// through an empty list (a crash, found by fuzz_scan), and a count of two billion in a small
// file, or values that are not numbers, kept it looping or allocating. MarkerLab checks the
// file first.
TEST_F(ScanIo, DamagedPlyFilesAreRefusedBeforeOpenMeshReadsThem) {
  const std::string vertex = "ply\nformat ascii 1.0\nelement vertex 1\n";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  // A binary body one short of its promise (3 x 12 bytes of vertices, then a face's count),
  // and one whose face promises 200 indices and holds 3.
  std::string cut = plyHeader("binary_little_endian", 3, 1);
  for (int i = 0; i < 9; ++i) putLittleEndian(cut, 1.0f);
  std::string longList = cut;
  putLittleEndian(longList, std::uint8_t{200});
  for (int i = 0; i < 3; ++i) putLittleEndian(longList, std::int32_t{i});
  expectRefused(
      dir_,
      {
          {"early.ply",
           "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n",
           "header line 3: a property before any element"},
          // 3 vertices of 3 values and 1896711782 faces of at least a count: 2 bytes each.
          {"huge.ply", plyHeader("ascii", 3, 1896711782) + "0 0 0\n1 0 0\n0 1 0\n",
           "truncated: the header promises entries that need at least 3793423582 bytes, the file "
           "has 18 after its header"},
          {"open.ply", vertex + "property float x\n", "the PLY header has no 'end_header' line"},
          {"type.ply", vertex + "property flt x\nend_header\n0\n",
           "header line 4: expected 'property TYPE NAME'"},
          {"edge.ply", "ply\nformat ascii 1.0\nelement edge 1\nproperty int a\nend_header\n0\n",
           "header line 3: element 'edge' is not read"},
          {"flat.ply", vertex + "property float x\nproperty float y\nend_header\n0 0\n",
           "the vertex element has no x, y and z properties"},
          {"bare.ply", vertex + xyz + "element face 1\nproperty int a\nend_header\n0 0 0\n0\n",
           "the face element has no vertex_indices list"},
          {"fmt.ply", "ply\nformat text 1.0\nend_header\n",
           "header line 2: expected 'format ascii|"},
          // The body as the header describes it: numbers, integers for the indices, whole lists.
          {"value.ply", plyHeader("ascii", 1, 2) + "3 0 .1-2\n10 0\n0 0 10\n3 0 .1 2\n",
           "vertex 0: expected a number, found '.1-2'"},
          {"index.ply", plyHeader("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n",
           "face 0: expected an integer, found '1.5'"},
          {"list.ply", plyHeader("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n",
           "face 0: the file ends inside it"},
          {"long.ply", longList, "face 0: the file ends inside it"},
          {"short.ply", cut,
           "truncated: the header promises entries that need at least 37 bytes, the file has 36 "
           "after its header"},
      });
}

// OpenMesh's OFF reader leaves its counts uninitialised when they do not parse and then reads
// that many entries (it allocated until memory ran out on fuzz_scan's input): MarkerLab checks
// the counts and every line they promise first.
TEST_F(ScanIo, DamagedOffFilesAreRefusedBeforeOpenMeshReadsThem) {
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n";
  expectRefused(dir_,
                {
                    {"counts.off",
                     "OFF \x80\xff"
                     "0\xff\xff\n1 3\n",
                     "line 1: expected the keyword [ST][C][N]OFF alone on the first line"},
                    {"two.off", "OFF\n3 1\n" + vertices,
                     "line 2: expected the counts 'VERTICES FACES EDGES' (three integers >= 0)"},
                    {"vertex.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
                     "line 4: vertex 1: expected x y z"},
                    {"few.off", "OFF\n3 1 0\n" + vertices + "4 0 1 2\n",
                     "line 6: face 0: 4 vertices promised, 3 values on the line"},
                    {"faces.off", "OFF\n3 2 0\n" + vertices + "3 0 1 2\n",
                     "truncated: the counts promise 2 faces, the file ends after 1"},
                    {"binary.off", std::string("OFF BINARY\n\0\0\0\3", 15),
                     "line 1: binary OFF is not supported"},
                });
}

TEST_F(ScanIo, ConcurrentReadsGiveTheSameMeshes) {
  // OpenMesh's readers are shared singletons; readScan must serialise them.
  std::string ply = plyHeader("ascii", 5, 2);
  for (const auto& p : kPoints)
    ply += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  ply += "4 0 1 2 3\n3 3 2 4\n";
  const fs::path plyFile = write("small.ply", ply);
  const fs::path offFile = write("small.off",
                                 "OFF\n5 2 0\n0 0 0\n10.5 0 0\n10.5 20.25 0\n"
                                 "0 20.25 -3.125\n5 30 1.5\n4 0 1 2 3\n3 3 2 4\n");
  std::vector<std::thread> threads;
  std::vector<int> failures(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 25; ++i) {
        const ScanMesh m = readScan((i + t) % 2 ? plyFile : offFile);
        if (m.vertices.rows() != 5 || m.triangles.rows() != 3 || m.vertices(3, 2) != -3.125)
          ++failures[static_cast<std::size_t>(t)];
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(failures, std::vector<int>(4, 0));
}
