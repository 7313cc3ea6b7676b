#include "text_util.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <system_error>

#include "file_error.h"

namespace markerlab::text_util {

namespace fs = std::filesystem;

std::ifstream openForReading(const fs::path& path, const std::string& kind) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path, "", "no such file");
  if (fs::is_directory(path, ec)) throw FileError(path, "", "is a folder, not a " + kind + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
  return in;
}

std::string readTextFile(const fs::path& path, const std::string& kind) {
  std::ifstream in = openForReading(path, kind);
  std::error_code ec;
  // In one read where the size is known (a character at a time through an iterator costs
  // more than parsing the text), then whatever is left: a file that grew, or one whose size
  // the file system does not know.
  std::string text;
  if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size > 0) {
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), static_cast<std::streamsize>(size));
    text.resize(static_cast<std::size_t>(in.gcount()));
  }
  char buffer[1 << 14];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0)
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw FileError(path, "", "read failed");
  return text;
}

LineReader::LineReader(const fs::path& path, const std::string& kind, std::size_t pieceBytes)
    : path_(path),
      in_(openForReading(path, kind)),
      pieceBytes_(std::max<std::size_t>(1, pieceBytes)) {
  // A piece is zero-filled before it is read into: a small file's is no larger than the file
  // (one byte more, so that the first read meets its end).
  std::error_code ec;
  if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size < pieceBytes_)
    pieceBytes_ = static_cast<std::size_t>(size) + 1;
  readPiece();
  fileEmpty_ = buffer_.empty();
  while (buffer_.size() < 3 && readPiece()) {
  }
  if (std::string_view(buffer_).starts_with("\xEF\xBB\xBF")) at_ = 3;
}

bool LineReader::readPiece() {
  if (ended_) return false;
  const std::size_t had = buffer_.size();
  buffer_.resize(had + pieceBytes_);
  in_.read(buffer_.data() + had, static_cast<std::streamsize>(pieceBytes_));
  buffer_.resize(had + static_cast<std::size_t>(in_.gcount()));
  if (in_.bad())
    throw FileError(path_, "", "read failed after line " + std::to_string(lineNumber_));
  if (!in_) ended_ = true;
  return buffer_.size() > had;
}

bool LineReader::next(std::string_view& line) {
  std::size_t end;
  while ((end = buffer_.find('\n', at_)) == std::string::npos) {
    // The line so far moves to the front, and the next piece goes after it.
    buffer_.erase(0, at_);
    at_ = 0;
    if (!readPiece()) break;
  }
  if (end == std::string::npos) {
    if (at_ >= buffer_.size()) return false;
    end = buffer_.size();
  }
  line = std::string_view(buffer_.data() + at_, end - at_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  at_ = end + 1;
  ++lineNumber_;
  return true;
}

std::vector<std::string_view> splitCells(std::string_view line, char separator) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = line.find(separator, start);
    if (at == std::string_view::npos) {
      cells.push_back(line.substr(start));
      return cells;
    }
    cells.push_back(line.substr(start, at - start));
    start = at + 1;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

std::string lowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return extension;
}

std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 24;
  // Appended piece by piece: g++ 12 at -O3 warns of an overlap (-Wrestrict, a false alarm) in
  // the chain of + operators here.
  std::string out = "'";
  out.append(token.substr(0, kMax));
  out += token.size() > kMax ? "...'" : "'";
  return out;
}

std::string printable(std::string_view s) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) {
      out += c;
    } else {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xF];
    }
  }
  return out;
}

bool parseDouble(std::string_view s, double& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(value);
}

bool isNanText(std::string_view s) {
  return s.size() == 3 && (s[0] == 'n' || s[0] == 'N') && (s[1] == 'a' || s[1] == 'A') &&
         (s[2] == 'n' || s[2] == 'N');
}

void appendNumber(std::string& out, double v) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

}  // namespace markerlab::text_util
