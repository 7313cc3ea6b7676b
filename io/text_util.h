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

// The lines of `text` without their "\n" or "\r\n", after a UTF-8 byte order mark. Views into
// `text`; line i is line i + 1 as an editor counts.
std::vector<std::string_view> splitLines(const std::string& text);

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
