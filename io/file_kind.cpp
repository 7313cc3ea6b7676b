#include "file_kind.h"

#include <algorithm>
#include <fstream>
#include <system_error>
#include <vector>

#include "file_error.h"
#include "text_util.h"

namespace markerlab {

namespace fs = std::filesystem;

namespace {

std::string_view withoutByteOrderMark(std::string_view s) {
  if (s.starts_with("\xEF\xBB\xBF")) s.remove_prefix(3);
  return s;
}

// The first line of `s` that is not blank (and, with skipComments, does not start with '#'),
// without its line end. Never reads past `s`: a long line is cut where the sample ends.
std::string_view firstLine(std::string_view s, bool skipComments) {
  s = withoutByteOrderMark(s);
  while (!s.empty()) {
    const std::size_t end = s.find('\n');
    std::string_view line = text_util::trim(s.substr(0, end));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty() && !(skipComments && line.front() == '#')) return line;
    if (end == std::string_view::npos) break;
    s.remove_prefix(end + 1);
  }
  return {};
}

bool isText(std::string_view s) {
  return std::none_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f';
  });
}

// The value of the first "format" key, if the sample has one: MarkerLab writes it first.
std::string jsonFormat(std::string_view s) {
  const std::size_t key = s.find("\"format\"");
  if (key == std::string_view::npos) return {};
  std::size_t i = key + 8;
  const auto skipBlanks = [&] {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n')) ++i;
  };
  skipBlanks();
  if (i >= s.size() || s[i] != ':') return {};
  ++i;
  skipBlanks();
  if (i >= s.size() || s[i] != '"') return {};
  const std::size_t end = s.find('"', i + 1);
  return end == std::string_view::npos ? std::string() : std::string(s.substr(i + 1, end - i - 1));
}

// MarkerLab's own JSON files: the kind, its "format" and how a message names it.
struct MarkerLabFormat {
  FileKind kind;
  const char* format;
  const char* asExpected;  // "a study": what was expected, in a message
};
constexpr MarkerLabFormat kFormats[] = {
    {FileKind::Study, "markerlab-study", "a study"},
    {FileKind::Layout, "markerlab-layout", "a layout"},
    {FileKind::Results, "markerlab-results", "a results file"},
};

// The entry of `kind`, one of the three (the results file's for any other).
const MarkerLabFormat& formatOf(FileKind kind) {
  for (const MarkerLabFormat& f : kFormats)
    if (f.kind == kind) return f;
  return kFormats[2];
}

FileKind jsonKind(std::string_view first) {
  const std::string format = jsonFormat(first);
  for (const MarkerLabFormat& f : kFormats)
    if (format == f.format) return f.kind;
  return FileKind::OtherJson;
}

bool isObjStatement(std::string_view line) {
  for (const std::string_view s :
       {"v ", "vn ", "vt ", "f ", "o ", "g ", "s ", "mtllib ", "usemtl ", "v\t", "f\t"})
    if (line.starts_with(s)) return true;
  return false;
}

FileKind textKind(std::string_view first) {
  const std::string_view line = firstLine(first, false);
  if (line.starts_with("{")) return jsonKind(first);
  if (line == "ply") return FileKind::PlyScan;
  if (line.starts_with("OFF")) return FileKind::OffScan;
  if (line.starts_with("solid")) return FileKind::StlScan;
  if (looksLikeTrc(first)) return FileKind::TrcTake;
  if (looksLikeCsvTake(first)) return FileKind::CsvTake;
  if (text_util::trim(text_util::splitCells(firstLine(first, true), ',')[0]) == "frame")
    return FileKind::WeightsCsv;
  if (isObjStatement(firstLine(first, true))) return FileKind::ObjScan;
  return FileKind::Text;
}

}  // namespace

std::string firstBytes(const fs::path& path, std::size_t count) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(count, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return bytes;
}

bool looksLikeC3d(const fs::path& path, std::string_view first) {
  // The key byte and a processor type where the parameter pointer says: a text file whose
  // second character is 'P' passes the first test, hardly the second.
  if (first.size() < 512 || static_cast<unsigned char>(first[1]) != 0x50) return false;
  const std::size_t parameterBlock = static_cast<unsigned char>(first[0]);
  if (parameterBlock < 2) return false;
  const std::size_t processorAt = (parameterBlock - 1) * 512 + 3;
  unsigned char processor = 0;
  if (processorAt < first.size()) {
    processor = static_cast<unsigned char>(first[processorAt]);
  } else {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(processorAt));
    char c = 0;
    if (!in.get(c)) return false;
    processor = static_cast<unsigned char>(c);
  }
  return processor >= 84 && processor <= 86;
}

bool looksLikeTrc(std::string_view first) {
  return firstLine(first, false).starts_with("PathFileType");
}

bool looksLikeCsvTake(std::string_view first) {
  const std::vector<std::string_view> cells = text_util::splitCells(firstLine(first, true), ',');
  return cells.size() >= 4 && (cells.size() - 1) % 3 == 0 && text_util::trim(cells[0]) == "frame" &&
         text_util::trim(cells[1]).ends_with("_X");
}

FileKind fileKindOf(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return FileKind::Missing;
  if (fs::is_directory(path, ec)) return FileKind::Folder;
  const std::string first = firstBytes(path);
  if (first.empty()) return FileKind::Empty;
  if (looksLikeC3d(path, first)) return FileKind::C3dTake;
  if (isText(first)) return textKind(first);
  if (text_util::lowerExtension(path) == ".stl")
    return FileKind::StlScan;  // binary STL has no signature
  return FileKind::Binary;
}

std::string describeFileKind(FileKind kind, std::string_view first) {
  switch (kind) {
    case FileKind::Missing:
      return "no such file";
    case FileKind::Folder:
      return "a folder";
    case FileKind::Empty:
      return "an empty file";
    case FileKind::C3dTake:
      return "a C3D take";
    case FileKind::TrcTake:
      return "a TRC take";
    case FileKind::CsvTake:
      return "a CSV take";
    case FileKind::WeightsCsv:
      return "a blendshape weights table (CSV)";
    case FileKind::Study:
      return "a MarkerLab study";
    case FileKind::Layout:
      return "a MarkerLab layout";
    case FileKind::Results:
      return "a MarkerLab results file";
    case FileKind::OtherJson:
      return "a JSON file that is not one of MarkerLab's (no \"format\": \"markerlab-...\")";
    case FileKind::ObjScan:
      return "an OBJ scan";
    case FileKind::PlyScan:
      return "a PLY scan";
    case FileKind::OffScan:
      return "an OFF scan";
    case FileKind::StlScan:
      return "an STL scan";
    case FileKind::Text: {
      const std::string_view line = firstLine(first, false);
      return "text beginning '" + text_util::printable(line.substr(0, 40)) +
             (line.size() > 40 ? "...'" : "'");
    }
    case FileKind::Binary:
      break;
  }
  return "binary data of no known format";
}

std::string describeFile(const fs::path& path) {
  const FileKind kind = fileKindOf(path);
  return describeFileKind(kind, kind == FileKind::Text ? firstBytes(path) : std::string());
}

void refuseOtherKind(const fs::path& path, FileKind expected) {
  const FileKind kind = fileKindOf(path);
  switch (kind) {
    case FileKind::Study:
    case FileKind::Layout:
    case FileKind::Results:
      if (kind == expected) return;
      throw FileError(path, "format",
                      std::string("expected \"") + formatOf(expected).format + "\", found \"" +
                          formatOf(kind).format + "\": this is " + describeFileKind(kind) +
                          ", not " + formatOf(expected).asExpected);
    case FileKind::C3dTake:
    case FileKind::TrcTake:
    case FileKind::CsvTake:
    case FileKind::WeightsCsv:
    case FileKind::ObjScan:
    case FileKind::PlyScan:
    case FileKind::OffScan:
    case FileKind::StlScan:
      throw FileError(
          path, "",
          "this is " + describeFileKind(kind) + ", not " + formatOf(expected).asExpected +
              " (expected a JSON file with \"format\": \"" + formatOf(expected).format + "\")");
    default:
      return;  // the reader says exactly what is wrong
  }
}

}  // namespace markerlab
