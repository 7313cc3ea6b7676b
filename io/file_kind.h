#pragma once
// What a file is, judged by its content (BTK's CanReadFile): a take in one of the three
// formats, one of MarkerLab's own JSON files, a scan, or something else. The extension is only
// consulted for formats without a signature (binary STL). Used to pick a take reader, to
// refuse a results file or a layout opened where a study is expected, and by `info`.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace markerlab {

enum class FileKind {
  Missing,
  Folder,
  Empty,
  C3dTake,
  TrcTake,
  CsvTake,
  WeightsCsv,
  Study,
  Layout,
  Results,
  OtherJson,  // JSON without a MarkerLab "format"
  ObjScan,
  PlyScan,
  OffScan,
  StlScan,
  Text,  // none of the above
  Binary,
};

// The first bytes of a file that the content tests look at; empty for a missing file.
inline constexpr std::size_t kSniffBytes = 4096;
std::string firstBytes(const std::filesystem::path& path, std::size_t count = kSniffBytes);

// The content tests, on the first bytes of a file (`path` is read further where a format
// needs it: the C3D processor byte can lie past the first bytes).
bool looksLikeC3d(const std::filesystem::path& path, std::string_view first);
bool looksLikeTrc(std::string_view first);      // "PathFileType" on line 1
bool looksLikeCsvTake(std::string_view first);  // header "frame,<name>_X,<name>_Y,<name>_Z,..."

FileKind fileKindOf(const std::filesystem::path& path);

// "a C3D take", "a MarkerLab results file", "text beginning 'HIERARCHY'" ...: for messages
// saying what a file is when it is not what was expected. `first`: the file's first bytes,
// quoted for Text.
std::string describeFileKind(FileKind kind, std::string_view first = {});
std::string describeFile(const std::filesystem::path& path);  // describeFileKind(fileKindOf)

// Throws FileError "<path>: format: expected "markerlab-study", found "markerlab-results":
// this is a MarkerLab results file, not a study" (for a study, layout or results file
// expected as `expected`) when the content is a file of another known kind. Says nothing
// about a file of the expected kind or of no known kind: the format's reader then reports the
// exact fault. `expected` is Study, Layout or Results.
void refuseOtherKind(const std::filesystem::path& path, FileKind expected);

}  // namespace markerlab
