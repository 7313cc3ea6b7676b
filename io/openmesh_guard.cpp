#include "openmesh_guard.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "file_error.h"
#include "text_util.h"

namespace markerlab {

namespace {

// The PLY types: bytes in a binary body, and whether the values are integers (signed ones may
// be negative).
struct PlyType {
  const char* name;
  int bytes;
  bool integer, isSigned;
};
constexpr PlyType kPlyTypes[] = {
    {"char", 1, true, true},     {"uchar", 1, true, false},   {"int8", 1, true, true},
    {"uint8", 1, true, false},   {"short", 2, true, true},    {"ushort", 2, true, false},
    {"int16", 2, true, true},    {"uint16", 2, true, false},  {"int", 4, true, true},
    {"uint", 4, true, false},    {"int32", 4, true, true},    {"uint32", 4, true, false},
    {"float", 4, false, true},   {"float32", 4, false, true}, {"double", 8, false, true},
    {"float64", 8, false, true},
};

// The type named `name`; null for none.
const PlyType* plyType(const std::string& name) {
  for (const PlyType& t : kPlyTypes)
    if (name == t.name) return &t;
  return nullptr;
}

// The whole of `text` as an integer.
bool isInteger(const std::string& text, long long& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

// An integer in [0, below).
bool isIndex(const std::string& text, long long below) {
  long long value = -1;
  return isInteger(text, value) && value >= 0 && value < below;
}

// A count of a header: an integer in [0, 2^31).
bool isCount(const std::string& text) {
  return isIndex(text, 2147483648LL);
}

// The words of a line. (In OFF files a '#' is not skipped as a comment: OpenMesh's OFF reader
// read a file with a comment line otherwise than a check that skipped it (it looped), so such
// a line fails the checks like any other.)
std::vector<std::string> wordsOf(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

struct PlyProperty {
  bool list = false;
  const PlyType* type = nullptr;       // of the value, or of a list's items
  const PlyType* countType = nullptr;  // of a list's length
  std::string name;
};
struct PlyElement {
  std::string name;
  long long entries = 0, leastBytes = 0;  // the fewest bytes an entry can take in the body
  std::vector<PlyProperty> properties;
};

bool isNumber(const std::string& text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

std::string entryName(const PlyElement& e, long long i) {
  return e.name + " " + std::to_string(i);
}

// ASCII: every value a number (an integer where the type is), every list as long as its count.
void checkAsciiBody(const std::filesystem::path& path, std::istream& in,
                    const std::vector<PlyElement>& elements) {
  std::string token;
  for (const PlyElement& e : elements)
    for (long long i = 0; i < e.entries; ++i)
      for (const PlyProperty& p : e.properties) {
        long long count = 1;
        if (p.list) {
          if (!(in >> token) || !isInteger(token, count) || count < 0)
            throw FileError(path, entryName(e, i),
                            "expected a list's length, found " +
                                (in ? text_util::quoted(token) : "the end of the file"));
        }
        for (long long k = 0; k < count; ++k) {
          long long integer = 0;
          if (!(in >> token)) throw FileError(path, entryName(e, i), "the file ends inside it");
          if (p.type->integer ? !isInteger(token, integer) : !isNumber(token))
            throw FileError(path, entryName(e, i),
                            std::string("expected ") +
                                (p.type->integer ? "an integer" : "a number") + ", found " +
                                text_util::quoted(token));
        }
      }
}

// Binary: every list's length read as the header says, and the list inside the file.
void checkBinaryBody(const std::filesystem::path& path, const std::string& body, bool bigEndian,
                     const std::vector<PlyElement>& elements) {
  std::size_t at = 0;
  auto need = [&](const PlyElement& e, long long i, long long bytes) {
    if (bytes < 0 || static_cast<unsigned long long>(bytes) > body.size() - at)
      throw FileError(path, entryName(e, i), "the file ends inside it");
  };
  for (const PlyElement& e : elements)
    for (long long i = 0; i < e.entries; ++i)
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          need(e, i, p.type->bytes);
          at += static_cast<std::size_t>(p.type->bytes);
          continue;
        }
        const int countBytes = p.countType->bytes;
        need(e, i, countBytes);
        unsigned char raw[8] = {};
        for (int b = 0; b < countBytes; ++b)
          raw[bigEndian ? countBytes - 1 - b : b] = static_cast<unsigned char>(body[at + b]);
        at += static_cast<std::size_t>(countBytes);
        std::uint64_t bits = 0;
        for (int b = countBytes - 1; b >= 0; --b) bits = (bits << 8) | raw[b];
        const bool negative = p.countType->isSigned && (bits >> (8 * countBytes - 1)) != 0;
        if (negative || !p.countType->integer)
          throw FileError(path, entryName(e, i), "a list's length is not a count");
        const long long bytes = static_cast<long long>(bits) * p.type->bytes;
        need(e, i, bytes);
        at += static_cast<std::size_t>(bytes);
      }
}

// What OpenMesh reads a scan from: a vertex element with scalar x, y and z, and the faces'
// vertices as a list (vertex_indices or vertex_index). Without them it read on and ran out of
// memory (found by fuzz_scan).
void checkPositionsAndFaces(const std::filesystem::path& path,
                            const std::vector<PlyElement>& elements) {
  for (const PlyElement& e : elements) {
    auto has = [&](const std::string& name, bool list) {
      for (const PlyProperty& p : e.properties)
        if (p.name == name && p.list == list) return true;
      return false;
    };
    if (e.name == "vertex" && !(has("x", false) && has("y", false) && has("z", false)))
      throw FileError(path, "", "the vertex element has no x, y and z properties");
    if (e.name == "face" && !has("vertex_indices", true) && !has("vertex_index", true))
      throw FileError(path, "", "the face element has no vertex_indices list");
  }
}

// OpenMesh reads as many entries as the header promises, whatever the file holds, from a stream
// whose failures it tests only at the end. A body too short for the counts, or one whose values
// do not fit its header, is refused here.
void checkBody(const std::filesystem::path& path, std::ifstream& in, std::size_t headerBytes,
               const std::string& format, const std::vector<PlyElement>& elements) {
  const bool ascii = format == "ascii";
  in.seekg(0, std::ios::end);
  const auto size = static_cast<long long>(in.tellg());
  const long long body = size - static_cast<long long>(headerBytes);
  long long least = 0;
  for (const PlyElement& e : elements) least += e.entries * e.leastBytes;
  const long long lastSeparator = ascii && least > 0 ? 1 : 0;  // the file's last value needs none
  if (least - lastSeparator > body)
    throw FileError(path, "",
                    "truncated: the header promises entries that need at least " +
                        std::to_string(least) + " bytes, the file has " + std::to_string(body) +
                        " after its header");
  in.clear();
  in.seekg(static_cast<std::streamoff>(headerBytes));
  if (ascii) return checkAsciiBody(path, in, elements);
  std::string bytes(static_cast<std::size_t>(std::max(0LL, body)), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  checkBinaryBody(path, bytes, format == "binary_big_endian", elements);
}

}  // namespace

void checkPlyFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "", "cannot open");
  // A header is a few hundred bytes; a file without end_header in the first 1 MB is not PLY.
  constexpr std::size_t kMaxHeaderBytes = 1 << 20;
  std::size_t bytes = 0, number = 0;
  std::string format;
  std::vector<PlyElement> elements;
  for (std::string line; std::getline(in, line);) {
    ++number;
    bytes += line.size() + 1;
    if (bytes > kMaxHeaderBytes) break;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string> w = wordsOf(line);
    const std::string place = "header line " + std::to_string(number);
    if (number == 1) {
      if (w.size() != 1 || w[0] != "ply") throw FileError(path, place, "expected 'ply'");
      continue;
    }
    if (number == 2) {
      if (w.size() != 3 || w[0] != "format" ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian") ||
          w[2] != "1.0")
        throw FileError(path, place,
                        "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      format = w[1];
      continue;
    }
    if (w.empty()) continue;  // OpenMesh reads the header word by word
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (w.size() != 1) throw FileError(path, place, "expected 'end_header' alone");
      checkPositionsAndFaces(path, elements);
      checkBody(path, in, bytes, format, elements);
      return;
    }
    if (w[0] == "element") {
      if (w.size() != 3 || !isCount(w[2]))
        throw FileError(path, place, "expected 'element NAME COUNT' with a count >= 0");
      // OpenMesh's reader loops on an element it does not know in a binary body.
      if (w[1] != "vertex" && w[1] != "face")
        throw FileError(path, place,
                        "element " + text_util::quoted(w[1]) +
                            " is not read (a scan holds vertex and face elements)");
      elements.push_back({w[1], std::stoll(w[2]), 0, {}});
      continue;
    }
    if (w[0] == "property") {
      if (elements.empty()) throw FileError(path, place, "a property before any element");
      const bool scalar = w.size() == 3 && plyType(w[1]);
      const bool list = w.size() == 5 && w[1] == "list" && plyType(w[2]) && plyType(w[3]);
      if (!scalar && !list)
        throw FileError(path, place,
                        "expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE "
                        "NAME' with PLY types (char, uchar, ..., float, double)");
      // ASCII: a digit and a separator at least; binary: the value, or a list's count.
      const PlyProperty property = scalar ? PlyProperty{false, plyType(w[1]), nullptr, w[2]}
                                          : PlyProperty{true, plyType(w[3]), plyType(w[2]), w[4]};
      elements.back().leastBytes +=
          format == "ascii" ? 2 : (scalar ? property.type : property.countType)->bytes;
      elements.back().properties.push_back(property);
      continue;
    }
    throw FileError(path, place,
                    "unknown header keyword (expected element, property, comment or end_header)");
  }
  throw FileError(path, "", "the PLY header has no 'end_header' line");
}

namespace {

bool isOffKeyword(std::string w) {
  for (const char* prefix : {"ST", "C", "N"})
    if (w.rfind(prefix, 0) == 0) w = w.substr(std::string(prefix).size());
  return w == "OFF";
}

}  // namespace

void checkOffFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "", "cannot open");
  std::size_t number = 0;
  // The next line with words, and its number; empty at the end of the file.
  auto nextWords = [&]() {
    for (std::string line; std::getline(in, line);) {
      ++number;
      std::vector<std::string> w = wordsOf(line);
      if (!w.empty()) return w;
    }
    return std::vector<std::string>();
  };
  auto place = [&]() { return "line " + std::to_string(number); };
  std::vector<std::string> w = nextWords();
  if (w.empty()) throw FileError(path, "", "the OFF file is empty");
  // OpenMesh reads the keyword's line on its own, then exactly three counts.
  if (w.size() > 1 && w[1] == "BINARY")
    throw FileError(path, place(), "binary OFF is not supported (export ASCII OFF, PLY or OBJ)");
  if (w.size() != 1 || !isOffKeyword(w[0]))
    throw FileError(path, place(), "expected the keyword [ST][C][N]OFF alone on the first line");
  w = nextWords();
  if (w.size() != 3 || !isIndex(w[0], 2147483647LL) || !isIndex(w[1], 2147483647LL) ||
      !isIndex(w[2], 2147483647LL))
    throw FileError(path, w.empty() ? "" : place(),
                    "expected the counts 'VERTICES FACES EDGES' (three integers >= 0)");
  const long long vertices = std::stoll(w[0]), faces = std::stoll(w[1]);
  // The line of entry i of `count` (vertices or faces).
  auto entryLine = [&](long long i, long long count, const char* what) {
    std::vector<std::string> words = nextWords();
    if (words.empty())
      throw FileError(path, "",
                      "truncated: the counts promise " + std::to_string(count) + " " + what +
                          ", the file ends after " + std::to_string(i));
    return words;
  };
  for (long long v = 0; v < vertices; ++v) {
    w = entryLine(v, vertices, "vertices");
    if (w.size() < 3 || !isNumber(w[0]) || !isNumber(w[1]) || !isNumber(w[2]))
      throw FileError(path, place(), "vertex " + std::to_string(v) + ": expected x y z");
  }
  for (long long f = 0; f < faces; ++f) {
    w = entryLine(f, faces, "faces");
    const std::string face = "face " + std::to_string(f);
    if (!isIndex(w[0], 2147483647LL) || std::stoll(w[0]) < 1)
      throw FileError(path, place(), face + ": expected its vertex count first");
    const long long k = std::stoll(w[0]);
    if (static_cast<long long>(w.size()) - 1 < k)
      throw FileError(path, place(),
                      face + ": " + std::to_string(k) + " vertices promised, " +
                          std::to_string(w.size() - 1) + " values on the line");
    for (long long i = 1; i <= k; ++i)
      if (!isIndex(w[static_cast<std::size_t>(i)], vertices))
        throw FileError(path, place(),
                        face + ": '" + w[static_cast<std::size_t>(i)] +
                            "' is not a vertex index below " + std::to_string(vertices));
  }
}

}  // namespace markerlab
