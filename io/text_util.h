#pragma once
// Small pieces the readers share (the text formats CSV and TRC most of them): whole-file reading
// with FileErrors, lines, exact number parsing and shortest round-trip number printing.
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace markerlab::text_util {

// The file's bytes; FileError for a missing file, a folder ("is a folder, not a <kind> file")
// or a read failure.
std::string readTextFile(const std::filesystem::path& path, const std::string& kind);

// The file opened for reading in binary; FileError as readTextFile's for a missing file, a
// folder (named "not a `kind` file") or one that cannot be opened.
std::ifstream openForReading(const std::filesystem::path& path, const std::string& kind);

// The lines of a text file, read a piece at a time so that a long take's text is never held
// whole: without their "\n" or "\r\n", after a UTF-8 byte order mark, the last one also
// without an end; an end at the end of the file starts no further line.
class LineReader {
 public:
  // FileError as openForReading's; `pieceBytes` is how much is read at a time (tests).
  LineReader(const std::filesystem::path& path, const std::string& kind,
             std::size_t pieceBytes = std::size_t{1} << 20);
  // The next line, valid until the next call; false after the last.
  bool next(std::string_view& line);
  // The line last given, as an editor counts from 1; after the last, the number of lines.
  std::size_t lineNumber() const { return lineNumber_; }
  // Whether the file has no bytes at all (not even a byte order mark).
  bool fileEmpty() const { return fileEmpty_; }

 private:
  bool readPiece();  // appends to buffer_; false at the end of the file

  std::filesystem::path path_;
  std::ifstream in_;
  std::size_t pieceBytes_;
  std::string buffer_;
  std::size_t at_ = 0;  // the next line's start in buffer_
  std::size_t lineNumber_ = 0;
  bool ended_ = false;
  bool fileEmpty_ = false;
};

// `line` cut at every `separator`; always at least one cell.
std::vector<std::string_view> splitCells(std::string_view line, char separator);

std::string_view trim(std::string_view s);  // spaces and tabs at both ends

std::string upper(std::string s);

// Names for a message: "A, B, C".
std::string joinNames(const std::vector<std::string>& names);

// The path's extension in lower case (".c3d"), for choosing a format by it.
std::string lowerExtension(
    const std::filesystem::path& path);  // ASCII letters only: names in files are ASCII

// Text from a file for a message: bytes outside printable ASCII as \xNN.
std::string printable(std::string_view s);

// A token from a file for a message: in quotes, cut to 24 characters ("'...'" when cut).
std::string quoted(std::string_view token);

// The whole of `s` as a finite number (from_chars: locale-independent); a leading '+' is
// allowed. False for anything else, "1.5x" included.
bool parseDouble(std::string_view s, double& value);

bool isNanText(std::string_view s);  // "NaN" in any case

// Shortest text that reads back as the same double.
void appendNumber(std::string& out, double v);

}  // namespace markerlab::text_util
