#include "scan_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "atomic_file.h"
#include "file_error.h"
#include "openmesh_guard.h"
#include "text_util.h"

#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/OFFReader.hh>
#include <OpenMesh/Core/IO/reader/PLYReader.hh>
#include <OpenMesh/Core/IO/reader/STLReader.hh>
#include <OpenMesh/Core/System/omstream.hh>

namespace markerlab {
namespace {

namespace fs = std::filesystem;

// Distinguishes "not there" from "there but not readable" before any parser sees the file, so
// that neither OpenMesh's nor our own messages have to guess.
void requireReadableFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw FileError(path, "", "no such file");
  if (ec) throw FileError(path, "", "cannot open: " + ec.message());
  if (fs::is_directory(status)) throw FileError(path, "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
}

std::string lineName(std::size_t line) {
  return "line " + std::to_string(line);
}

bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// The non-blank run at `p`, advancing `p` past it; empty at the end of the line.
std::string_view nextToken(const char*& p, const char* end) {
  while (p < end && isBlank(*p)) ++p;
  const char* start = p;
  while (p < end && !isBlank(*p)) ++p;
  return {start, static_cast<std::size_t>(p - start)};
}

bool parseFinite(std::string_view token, double& value) {
  // from_chars rejects the '+' that some exporters write.
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

void appendFan(const std::vector<int>& polygon, std::vector<int>& triangles) {
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
    const int a = polygon[0], b = polygon[i], c = polygon[i + 1];
    // A repeated corner has no area and no orientation; renderers and normals choke on it.
    if (a == b || b == c || a == c) continue;
    triangles.insert(triangles.end(), {a, b, c});
  }
}

ScanMesh toScanMesh(const fs::path& path, const std::vector<double>& coords,
                    const std::vector<int>& triangles) {
  const std::size_t vertexCount = coords.size() / 3;
  if (vertexCount == 0) throw FileError(path, "", "no vertices");
  if (vertexCount > static_cast<std::size_t>(INT_MAX))
    throw FileError(path, "", "too many vertices (" + std::to_string(vertexCount) + ")");
  ScanMesh mesh;
  mesh.vertices =
      Eigen::Map<const VertexMatrix>(coords.data(), static_cast<Eigen::Index>(vertexCount), 3);
  mesh.triangles = Eigen::Map<const TriangleMatrix>(
      triangles.data(), static_cast<Eigen::Index>(triangles.size() / 3), 3);
  return mesh;
}

// OpenMesh's OBJ reader parses single precision, silently skips a `v` line it cannot parse
// (shifting every later index) and splits non-manifold faces onto duplicated vertices; this
// parser keeps doubles, names the line of any problem and never moves a vertex.
ScanMesh parseObj(const fs::path& path, std::string_view text) {
  std::vector<double> coords;
  std::vector<int> triangles;
  std::vector<int> polygon;
  coords.reserve(text.size() / 16);
  triangles.reserve(text.size() / 16);
  // Indices beyond the vertices read so far are legal OBJ only if the file defines them
  // later; they are checked once the count is known.
  struct ForwardReference {
    std::size_t line;
    long long index;  // 1-based, as written
  };
  std::vector<ForwardReference> forward;

  const char* p = text.data();
  const char* const textEnd = p + text.size();
  std::size_t line = 0;
  while (p < textEnd) {
    const char* eol =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(textEnd - p)));
    if (!eol) eol = textEnd;
    ++line;
    const char* cur = p;
    p = eol < textEnd ? eol + 1 : textEnd;

    const std::string_view keyword = nextToken(cur, eol);
    if (keyword.empty() || keyword[0] == '#') continue;

    if (keyword == "v") {
      // x y z, then an optional w or r g b [a] that positions do not need.
      double xyz[3];
      int count = 0;
      for (std::string_view token = nextToken(cur, eol); !token.empty();
           token = nextToken(cur, eol)) {
        double value;
        if (!parseFinite(token, value))
          throw FileError(
              path, lineName(line),
              "expected 'v x y z' with finite numbers, found " + text_util::quoted(token));
        if (count < 3) xyz[count] = value;
        ++count;
      }
      if (count < 3)
        throw FileError(path, lineName(line),
                        "expected 'v x y z', found " + std::to_string(count) + " number" +
                            (count == 1 ? "" : "s"));
      coords.insert(coords.end(), {xyz[0], xyz[1], xyz[2]});
    } else if (keyword == "f") {
      polygon.clear();
      const auto soFar = static_cast<long long>(coords.size() / 3);
      long long maxForward = 0;
      for (std::string_view token = nextToken(cur, eol); !token.empty();
           token = nextToken(cur, eol)) {
        // `a`, `a/t`, `a/t/n`, `a//n`: only the position index matters here.
        const char* tokenEnd = token.data() + token.size();
        long long index = 0;
        const auto [ptr, ec] = std::from_chars(token.data(), tokenEnd, index);
        if (ec != std::errc() || (ptr != tokenEnd && *ptr != '/'))
          throw FileError(path, lineName(line),
                          "expected a vertex index in 'f', found " + text_util::quoted(token));
        if (index == 0)
          throw FileError(path, lineName(line), "vertex index 0 in 'f' (OBJ counts from 1)");
        long long resolved;  // 0-based
        if (index < 0) {
          resolved = soFar + index;
          if (resolved < 0)
            throw FileError(path, lineName(line),
                            "relative vertex index " + std::to_string(index) +
                                " out of range: " + std::to_string(soFar) + " vertices precede it");
        } else {
          resolved = index - 1;
          if (resolved >= soFar) maxForward = std::max(maxForward, index);
        }
        if (resolved >= INT_MAX)
          throw FileError(path, lineName(line),
                          "vertex index " + std::to_string(index) + " out of range");
        polygon.push_back(static_cast<int>(resolved));
      }
      if (polygon.size() < 3)
        throw FileError(
            path, lineName(line),
            "a face needs at least 3 vertices, found " + std::to_string(polygon.size()));
      if (maxForward > 0) forward.push_back({line, maxForward});
      appendFan(polygon, triangles);
    }
    // Everything else (vt, vn, g, o, s, usemtl, mtllib, l, ...) carries nothing a scan needs.
  }

  const auto total = static_cast<long long>(coords.size() / 3);
  for (const ForwardReference& ref : forward)
    if (ref.index > total)
      throw FileError(path, lineName(ref.line),
                      "vertex index " + std::to_string(ref.index) + " out of range: the file has " +
                          std::to_string(total) + " vertices");
  return toScanMesh(path, coords, triangles);
}

// Receives what an OpenMesh reader finds, in file order, without building a halfedge mesh: a
// real mesh would reject non-manifold faces or split them onto duplicated vertices, which
// would break the vertex correspondence between parallel blendshapes.
class CollectingImporter final : public OpenMesh::IO::BaseImporter {
 public:
  using VertexHandle = OpenMesh::VertexHandle;
  using FaceHandle = OpenMesh::FaceHandle;
  using HalfedgeHandle = OpenMesh::HalfedgeHandle;
  using EdgeHandle = OpenMesh::EdgeHandle;
  using StatusInfo = OpenMesh::Attributes::StatusInfo;

  std::vector<double> coords;
  std::vector<int> triangles;
  std::size_t faceCount = 0;
  std::string firstError;  // place and message of the first bad face
  std::string firstErrorPlace;
  bool reserved = false;
  std::size_t promisedVertices = 0;

  VertexHandle add_vertex(const OpenMesh::Vec3f& p) override { return push(p[0], p[1], p[2]); }
  VertexHandle add_vertex(const OpenMesh::Vec3d& p) override { return push(p[0], p[1], p[2]); }
  VertexHandle add_vertex() override { return push(0.0, 0.0, 0.0); }
  void set_point(VertexHandle vh, const OpenMesh::Vec3f& p) override {
    if (vh.idx() < 0 || static_cast<std::size_t>(vh.idx()) >= coords.size() / 3) return;
    const auto i = static_cast<std::size_t>(vh.idx()) * 3;
    coords[i] = p[0];
    coords[i + 1] = p[1];
    coords[i + 2] = p[2];
  }

  FaceHandle add_face(const VHandles& indices) override {
    const std::size_t face = faceCount++;
    const std::size_t vertexCount = coords.size() / 3;
    if (indices.size() < 3) {
      // OpenMesh's text readers keep going after a parse failure and hand over empty faces.
      fail(face, "a face needs at least 3 vertices, found " + std::to_string(indices.size()) +
                     " (malformed or truncated file?)");
      return FaceHandle(static_cast<int>(face));
    }
    polygon_.clear();
    for (const VertexHandle& vh : indices) {
      if (vh.idx() < 0 || static_cast<std::size_t>(vh.idx()) >= vertexCount) {
        fail(face, "vertex index " + std::to_string(static_cast<unsigned>(vh.idx())) +
                       " out of range: the file has " + std::to_string(vertexCount) + " vertices");
        return FaceHandle(static_cast<int>(face));
      }
      polygon_.push_back(vh.idx());
    }
    appendFan(polygon_, triangles);
    return FaceHandle(static_cast<int>(face));
  }

  void reserve(unsigned int nV, unsigned int, unsigned int) override {
    reserved = true;
    promisedVertices = nV;
  }
  size_t n_vertices() const override { return coords.size() / 3; }
  size_t n_faces() const override { return faceCount; }
  size_t n_edges() const override { return 0; }

  // Everything below is attribute or connectivity data a scan does not keep.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3d&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec4f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_status(VertexHandle, const StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(HalfedgeHandle, const StatusInfo&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(EdgeHandle, const StatusInfo&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4f&) override {}
  void set_status(FaceHandle, const StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  VertexHandle push(double x, double y, double z) {
    coords.insert(coords.end(), {x, y, z});
    return VertexHandle(static_cast<int>(coords.size() / 3 - 1));
  }
  void fail(std::size_t face, std::string what) {
    if (!firstError.empty()) return;
    firstErrorPlace = "face " + std::to_string(face);
    firstError = std::move(what);
  }

  std::vector<int> polygon_;
};

// OpenMesh reports on its omerr/omlog/omout streams, which go to the console. While a file is
// read their stream buffer is swapped for ours, so that the user sees the message inside our
// FileError rather than as stray console noise. Swapping rdbuf rather than using mostream's
// connect/disconnect matters: disconnect never frees the target that connect allocated.
class CapturedOpenMeshOutput {
 public:
  CapturedOpenMeshOutput() {
    for (std::size_t s = 0; s < kStreams; ++s) previous_[s] = stream(s).rdbuf(&buffer_);
  }
  ~CapturedOpenMeshOutput() {
    for (std::size_t s = 0; s < kStreams; ++s) {
      stream(s).flush();
      stream(s).rdbuf(previous_[s]);
    }
  }
  CapturedOpenMeshOutput(const CapturedOpenMeshOutput&) = delete;
  CapturedOpenMeshOutput& operator=(const CapturedOpenMeshOutput&) = delete;

  // The captured lines joined with "; ", for a one-line error message.
  std::string text() {
    for (std::size_t s = 0; s < kStreams; ++s) stream(s).flush();
    std::string joined;
    std::istringstream lines(buffer_.str());
    for (std::string line; std::getline(lines, line);) {
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos) continue;
      if (!joined.empty()) joined += "; ";
      joined += line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    }
    return joined;
  }

 private:
  static constexpr std::size_t kStreams = 3;
  static OpenMesh::mostream& stream(std::size_t s) {
    return s == 0 ? omerr() : s == 1 ? omlog() : omout();
  }

  std::stringbuf buffer_;
  std::streambuf* previous_[kStreams] = {};
};

// How OpenMesh is handed the file. Its text readers ignore stream failures: a token that is not
// a number leaves the stream failed and the rest of the file read as zeros or garbage. Given our
// own stream, that failure stays visible afterwards. ASCII STL is the exception: its reader
// stops on a failed getline at the end of every file, so it keeps the file name.
enum class Feed { Stream, FileName };

ScanMesh readWithOpenMesh(const fs::path& path, OpenMesh::IO::BaseReader& reader,
                          const std::string& format, Feed feed) {
  // OpenMesh's readers are process-wide singletons that keep per-file state (the parsed
  // header) in members, and the output redirection is global too: one file at a time.
  static std::mutex openMeshMutex;
  const std::lock_guard<std::mutex> lock(openMeshMutex);
  CapturedOpenMeshOutput output;
  const std::string name = path.string();

  // can_u_read parses the header and primes the reader's state for read().
  if (!reader.can_u_read(name)) {
    const std::string log = output.text();
    throw FileError(path, "", "not a valid " + format + " file" + (log.empty() ? "" : ": " + log));
  }
  CollectingImporter importer;
  OpenMesh::IO::Options options;  // positions only
  bool ok = false;
  bool streamFailed = false;
  if (feed == Feed::Stream) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
    ok = reader.read(in, importer, options);
    streamFailed = in.fail();
  } else {
    ok = reader.read(name, importer, options);
  }
  const std::string log = output.text();
  if (!ok)
    throw FileError(path, "",
                    "OpenMesh cannot read it as " + format + (log.empty() ? "" : ": " + log));
  if (streamFailed)
    throw FileError(path, "",
                    "malformed or truncated " + format +
                        " data: a value is not a number or the file ends early");
  if (!importer.firstError.empty())
    throw FileError(path, importer.firstErrorPlace, importer.firstError);
  const std::size_t vertexCount = importer.coords.size() / 3;
  if (importer.reserved && vertexCount < importer.promisedVertices)
    throw FileError(path, "",
                    "truncated: the header promises " + std::to_string(importer.promisedVertices) +
                        " vertices, the file holds " + std::to_string(vertexCount));
  return toScanMesh(path, importer.coords, importer.triangles);
}

void appendCoordinate(std::string& out, double value) {
  // Fixed with 6 decimals: within 5e-7 mm of the double, whatever its magnitude; the trailing
  // zeros carry nothing and would double the size of a 3-decimal scan.
  char buffer[400];
  const auto [ptr, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 6);
  (void)ec;  // 400 characters hold any finite double in fixed notation
  const char* end = ptr;
  while (end[-1] == '0') --end;
  if (end[-1] == '.') --end;
  std::string_view text(buffer, static_cast<std::size_t>(end - buffer));
  if (text == "-0") text = "0";
  out += text;
}

}  // namespace

ScanMesh readScan(const std::filesystem::path& path) {
  const std::string ext = text_util::lowerExtension(path);
  if (ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".stl")
    throw FileError(path, "",
                    "unsupported scan format '" + path.extension().string() +
                        "' (expected .obj, .ply, .off or .stl)");
  requireReadableFile(path);
  if (ext == ".obj") return parseObj(path, text_util::readTextFile(path, "OBJ"));
  if (ext == ".ply") {
    checkPlyFile(path);
    return readWithOpenMesh(path, OpenMesh::IO::PLYReader(), "PLY", Feed::Stream);
  }
  if (ext == ".off") {
    checkOffFile(path);
    return readWithOpenMesh(path, OpenMesh::IO::OFFReader(), "OFF", Feed::Stream);
  }
  return readWithOpenMesh(path, OpenMesh::IO::STLReader(), "STL", Feed::FileName);
}

void writeObj(const std::filesystem::path& path, const VertexMatrix& vertices,
              const TriangleMatrix& triangles) {
  const Eigen::Index n = vertices.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    if (!vertices.row(i).allFinite())
      throw FileError(path, "", "cannot write vertex " + std::to_string(i) + ": not finite");
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (triangles(t, k) < 0 || triangles(t, k) >= n)
        throw FileError(path, "",
                        "cannot write triangle " + std::to_string(t) + ": vertex " +
                            std::to_string(triangles(t, k)) + " does not exist (" +
                            std::to_string(n) + " vertices)");

  std::string out;
  out.reserve(static_cast<std::size_t>(n) * 36 + static_cast<std::size_t>(triangles.rows()) * 24);
  for (Eigen::Index i = 0; i < n; ++i) {
    out += "v ";
    appendCoordinate(out, vertices(i, 0));
    out += ' ';
    appendCoordinate(out, vertices(i, 1));
    out += ' ';
    appendCoordinate(out, vertices(i, 2));
    out += '\n';
  }
  char buffer[24];
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer,
                                           static_cast<long long>(triangles(t, k)) + 1);
      (void)ec;
      out.append(buffer, ptr);
    }
    out += '\n';
  }
  writeFileAtomically(path, out);
}

}  // namespace markerlab
