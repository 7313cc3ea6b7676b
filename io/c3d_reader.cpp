#include "c3d_reader.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "file_error.h"

namespace markerlab {
namespace {

namespace fs = std::filesystem;
// The file's bytes overwrite a new buffer at once: this allocator leaves it uninitialised
// instead of zeroing it first (a pass over megabytes, and the pages faulted in by the memset).
template <typename T>
struct UninitialisedAllocator : std::allocator<T> {
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: left as it is for a byte
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
using Bytes = std::vector<unsigned char, UninitialisedAllocator<unsigned char>>;

constexpr std::size_t kBlock = 512;

enum class Processor { Intel, Dec, Mips };

Bytes readWholeFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path, "", "no such file");
  if (fs::is_directory(path, ec)) throw FileError(path, "", "is a folder, not a C3D file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw FileError(path, "", "cannot determine the file size");
  in.seekg(0, std::ios::beg);
  Bytes bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (!in) throw FileError(path, "", "read failed after " + std::to_string(in.gcount()) + " bytes");
  return bytes;
}

// The byte order is explicit rather than "host order plus swap", so that the reader does not
// depend on the machine it runs on; compilers turn these into one load (and a bswap).
template <Processor P>
std::uint16_t loadU16(const unsigned char* b) {
  if constexpr (P == Processor::Mips)
    return static_cast<std::uint16_t>(b[0] << 8 | b[1]);
  else
    return static_cast<std::uint16_t>(b[0] | b[1] << 8);
}

template <Processor P>
std::int16_t loadI16(const unsigned char* b) {
  return static_cast<std::int16_t>(loadU16<P>(b));
}

template <Processor P>
float loadF32(const unsigned char* b) {
  const auto u = [b](int i) { return static_cast<std::uint32_t>(b[i]); };
  std::uint32_t bits;
  if constexpr (P == Processor::Mips)
    bits = u(0) << 24 | u(1) << 16 | u(2) << 8 | u(3);
  else if constexpr (P == Processor::Dec)  // VAX F: the 16-bit words are in the other order
    bits = u(2) | u(3) << 8 | u(0) << 16 | u(1) << 24;
  else
    bits = u(0) | u(1) << 8 | u(2) << 16 | u(3) << 24;
  const float value = std::bit_cast<float>(bits);
  // VAX F has exponent bias 129 against IEEE's 127 (with a hidden 0.1 instead of 1.): a
  // factor of 4, exact in binary.
  if constexpr (P == Processor::Dec)
    return value * 0.25f;
  else
    return value;
}

// Run-time dispatch for the header and parameters; the point data loop is instantiated per
// processor instead (see decodePoints).
struct Decoder {
  Processor processor = Processor::Intel;

  std::uint16_t u16(const unsigned char* b) const {
    return processor == Processor::Mips ? loadU16<Processor::Mips>(b)
                                        : loadU16<Processor::Intel>(b);
  }
  std::int16_t i16(const unsigned char* b) const { return static_cast<std::int16_t>(u16(b)); }
  float f32(const unsigned char* b) const {
    switch (processor) {
      case Processor::Dec:
        return loadF32<Processor::Dec>(b);
      case Processor::Mips:
        return loadF32<Processor::Mips>(b);
      case Processor::Intel:
        break;
    }
    return loadF32<Processor::Intel>(b);
  }
};

std::string placeOf(std::size_t offset) {
  return "parameter block " + std::to_string(offset / kBlock + 1) + " byte " +
         std::to_string(offset % kBlock + 1);
}

std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

std::string trimRight(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t')) s.pop_back();
  return s;
}

std::string trim(std::string s) {
  s = trimRight(std::move(s));
  std::size_t first = 0;
  while (first < s.size() && (s[first] == ' ' || s[first] == '\0' || s[first] == '\t')) ++first;
  return s.substr(first);
}

// Text from the file for a message: bytes outside printable ASCII as \xNN.
std::string printable(const std::string& s) {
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

struct Parameter {
  int groupId = 0;
  std::string group;  // upper case; empty when no group record has this parameter's id
  std::string name;   // upper case
  int type = 0;       // -1 char, 1 byte, 2 int16, 4 float
  std::vector<std::size_t> dims;
  std::size_t data = 0;  // file offset of the values
  std::size_t elements = 0;
};

struct Parameters {
  std::vector<Parameter> list;
  // Why the list ended before its end marker (or at an unusual one). Quoted in messages about
  // a missing parameter, since that is usually the real cause.
  std::string endNote;

  const Parameter* find(std::string_view group, std::string_view name) const {
    for (const Parameter& p : list)
      if (p.group == group && p.name == name) return &p;
    return nullptr;
  }
  std::string noteForMissing() const {
    return endNote.empty() ? "" : " (the parameter list ended early: " + endNote + ")";
  }
};

bool printableName(const std::string& name) {
  return std::all_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u >= 0x20 && u < 0x7F) || u == 0;  // NUL padding is trimmed later
  });
}

// Walks the group and parameter records. The walk only ever moves forward and stays below
// `bound`, so no file can make it loop or read outside the buffer. Garbage where a record
// was expected ends the list (recorded in endNote) rather than failing: real files end their
// lists in odd ways (c3d.org sample18), and the parameters read so far are usually enough.
Parameters parseParameters(const fs::path& path, const Bytes& file, const Decoder& dec,
                           std::size_t start, std::size_t bound) {
  Parameters out;
  std::vector<std::pair<int, std::string>> groups;
  const auto stop = [&out](std::size_t at, const std::string& why) {
    out.endNote = placeOf(at) + ": " + why;
  };
  std::size_t pos = start + 4;
  for (;;) {
    if (pos + 2 > bound) {
      stop(pos, "reached the end of the parameter section without an end marker");
      break;
    }
    const auto nameLength = static_cast<std::int8_t>(file[pos]);
    if (nameLength == 0) break;  // the documented end marker
    const auto groupId = static_cast<std::int8_t>(file[pos + 1]);
    const std::size_t n = static_cast<std::size_t>(std::abs(static_cast<int>(nameLength)));
    const std::size_t offsetField = pos + 2 + n;
    if (offsetField + 2 > bound) {
      stop(pos, "a record runs past the end of the parameter section");
      break;
    }
    std::string name(reinterpret_cast<const char*>(&file[pos + 2]), n);
    if (name[0] == '\0' || name[0] == ' ') {
      stop(pos, "a record with an empty name ends the list");
      break;
    }
    if (!printableName(name)) {
      stop(pos, "a record name has unprintable characters (not a parameter record)");
      break;
    }
    name = upper(trimRight(std::move(name)));
    if (groupId == 0) {
      stop(pos, "record '" + name + "' has group id 0 (expected non-zero)");
      break;
    }
    const std::int16_t offset = dec.i16(&file[offsetField]);
    // minimalEnd: where the next record can start at the earliest; contentEnd: where it
    // starts if the description length is right. Both are past the record's start.
    std::size_t minimalEnd = 0;
    std::size_t contentEnd = 0;
    if (groupId < 0) {
      minimalEnd = offsetField + 3;
      if (minimalEnd > bound) {
        stop(pos, "group record '" + name + "' runs past the end of the parameter section");
        break;
      }
      contentEnd = minimalEnd + file[offsetField + 2];
      groups.emplace_back(-groupId, name);
    } else {
      const std::size_t typeAt = offsetField + 2;
      if (typeAt + 2 > bound) {
        stop(pos, "parameter record '" + name + "' runs past the end of the parameter section");
        break;
      }
      const int type = static_cast<std::int8_t>(file[typeAt]);
      const std::size_t rank = file[typeAt + 1];
      if (type != -1 && type != 1 && type != 2 && type != 4) {
        stop(typeAt, "parameter '" + name + "' has type " + std::to_string(type) +
                         " (expected -1, 1, 2 or 4)");
        break;
      }
      if (rank > 7) {
        stop(typeAt + 1, "parameter '" + name + "' has " + std::to_string(rank) +
                             " dimensions (expected at most 7)");
        break;
      }
      const std::size_t dimsAt = typeAt + 2;
      if (dimsAt + rank > bound) {
        stop(pos, "parameter record '" + name + "' runs past the end of the parameter section");
        break;
      }
      Parameter p;
      p.groupId = groupId;
      p.name = name;
      p.type = type;
      p.elements = 1;
      for (std::size_t d = 0; d < rank; ++d) {
        p.dims.push_back(file[dimsAt + d]);
        p.elements *= p.dims.back();  // at most 255^7: no overflow in 64 bits
      }
      p.data = dimsAt + rank;
      const std::size_t dataSize = p.elements * static_cast<std::size_t>(std::abs(type));
      if (dataSize > bound || p.data + dataSize + 1 > bound) {
        stop(pos, "the values of parameter '" + name + "' (" + std::to_string(dataSize) +
                      " bytes) run past the end of the parameter section");
        break;
      }
      minimalEnd = p.data + dataSize + 1;
      contentEnd = minimalEnd + file[p.data + dataSize];
      out.list.push_back(std::move(p));
    }
    if (offset == 0) break;  // the documented "last record"
    if (offset < 0) {
      std::string record = name;
      for (const auto& [id, groupName] : groups)
        if (groupId > 0 && id == groupId) {
          record = groupName + ":" + name;
          break;
        }
      throw FileError(path, placeOf(offsetField),
                      "record '" + record + "' has next-record offset " + std::to_string(offset) +
                          ", pointing back into the parameter section (expected a positive "
                          "offset, or 0 for the last record)");
    }
    std::size_t next = offsetField + static_cast<std::size_t>(offset);
    // An offset that lands inside the record or outside the section disagrees with the
    // record's contents (the MIPS files of c3d.org sample02 have a byte-swapped one):
    // the contents are then the better guide.
    if (next < minimalEnd || next + 2 > bound) next = contentEnd;
    pos = next;
  }
  for (Parameter& p : out.list)
    for (const auto& [id, name] : groups)
      if (id == p.groupId) {
        p.group = name;
        break;
      }
  return out;
}

// Reads parameter values with the file's byte order; every read is inside the record that
// parseParameters checked against the buffer.
class ParameterValues {
 public:
  ParameterValues(const Bytes& file, const Decoder& dec, const Parameters& params)
      : file_(file), dec_(dec), params_(params) {}

  // Where to point the user: the parameter's value when it exists, else the header field
  // that stood in for it.
  std::string place(std::string_view group, std::string_view name,
                    const std::string& fallback) const {
    const Parameter* p = params_.find(group, name);
    return p ? placeOf(p->data) + " (" + std::string(group) + ":" + std::string(name) + ")"
             : fallback;
  }

  // The first value as a number; integers as unsigned 16 bits, since counts and block numbers
  // past 32767 are stored in int16 parameters by real writers.
  std::optional<double> number(std::string_view group, std::string_view name) const {
    const Parameter* p = params_.find(group, name);
    if (!p || p->elements == 0) return std::nullopt;
    const unsigned char* b = &file_[p->data];
    switch (p->type) {
      case 1:
        return static_cast<double>(b[0]);
      case 2:
        return static_cast<double>(dec_.u16(b));
      case 4:
        return static_cast<double>(dec_.f32(b));
      default:
        return std::nullopt;
    }
  }

  // A 32-bit frame number kept as two 16-bit words, low word first (TRIAL:ACTUAL_*_FIELD;
  // the order checked against c3d.org sample04).
  std::optional<double> longNumber(std::string_view group, std::string_view name) const {
    const Parameter* p = params_.find(group, name);
    if (!p || p->elements == 0) return std::nullopt;
    if (p->type != 2) return number(group, name);
    const unsigned char* b = &file_[p->data];
    double value = dec_.u16(b);
    if (p->elements >= 2) value += 65536.0 * dec_.u16(b + 2);
    return value;
  }

  // A char array [width, count...] as strings with trailing spaces removed.
  std::optional<std::vector<std::string>> strings(std::string_view group,
                                                  std::string_view name) const {
    const Parameter* p = params_.find(group, name);
    if (!p || p->type != -1) return std::nullopt;
    const std::size_t width = p->dims.empty() ? 1 : p->dims[0];
    std::vector<std::string> out;
    if (width == 0) return out;
    const std::size_t count = p->elements / width;
    out.reserve(count);
    const char* text = reinterpret_cast<const char*>(&file_[p->data]);
    for (std::size_t i = 0; i < count; ++i)
      out.push_back(trimRight(std::string(text + i * width, width)));
    return out;
  }

 private:
  const Bytes& file_;
  const Decoder& dec_;
  const Parameters& params_;
};

// One pass over the frames, instantiated per processor and storage so that the inner loop
// has no branches on either; writes straight into the take's row-major storage.
// Returns the number of samples marked valid whose coordinates are not finite.
template <Processor P, bool Float>
long decodePoints(const unsigned char* data, std::size_t frameBytes, [[maybe_unused]] float scale,
                  double factor, Take& take, Eigen::MatrixXf* residualWords) {
  long nonFinite = 0;
  constexpr std::size_t kValue = Float ? 4 : 2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index frames = take.positionsMm.rows();
  const int points = take.markerCount();
  for (Eigen::Index f = 0; f < frames; ++f) {
    const unsigned char* s = data + static_cast<std::size_t>(f) * frameBytes;
    double* row = take.positionsMm.data() + f * take.positionsMm.cols();
    for (int m = 0; m < points; ++m, s += 4 * kValue) {
      double x, y, z;
      float word;
      if constexpr (Float) {
        x = loadF32<P>(s);
        y = loadF32<P>(s + 4);
        z = loadF32<P>(s + 8);
        word = loadF32<P>(s + 12);
      } else {
        // Scaled in single precision, as the writers of float files do: c3d.org's float
        // variants hold exactly float(raw * scale), so both storages decode to the same
        // numbers. The rounding (< 1e-4 mm at 2 m) is far below the integer step anyway.
        x = static_cast<float>(loadI16<P>(s)) * scale;
        y = static_cast<float>(loadI16<P>(s + 2)) * scale;
        z = static_cast<float>(loadI16<P>(s + 4)) * scale;
        word = loadI16<P>(s + 6);
      }
      // An invalid sample's coordinates are meaningless (usually 0): a gap is NaN, never 0.
      // `!(word >= 0)` also catches a NaN word.
      const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      const bool valid = word >= 0.0f && finite;
      if (word >= 0.0f && !finite) ++nonFinite;
      row[3 * m] = valid ? x * factor : nan;
      row[3 * m + 1] = valid ? y * factor : nan;
      row[3 * m + 2] = valid ? z * factor : nan;
      if (residualWords) (*residualWords)(f, m) = word;
    }
  }
  return nonFinite;
}

template <Processor P>
long decodePoints(bool floatStorage, const unsigned char* data, std::size_t frameBytes, float scale,
                  double factor, Take& take, Eigen::MatrixXf* residualWords) {
  if (floatStorage)
    return decodePoints<P, true>(data, frameBytes, scale, factor, take, residualWords);
  return decodePoints<P, false>(data, frameBytes, scale, factor, take, residualWords);
}

// Parameter values can be any float; clamped before conversion so that a corrupt one cannot
// overflow an int (the checks after it then reject it, quoting the original value).
int clampToInt(double v) {
  if (!(v >= 0.0)) return -1;  // negative or NaN
  if (v >= 2147483647.0) return std::numeric_limits<int>::max();
  return static_cast<int>(v);
}

std::string numberText(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return std::to_string(v);
}

}  // namespace

Take readC3d(const fs::path& path, C3dInfo* info, Eigen::MatrixXf* residualWords) {
  const Bytes file = readWholeFile(path);
  const std::size_t size = file.size();
  if (size == 0) throw FileError(path, "", "the file is empty (expected a C3D file)");
  if (size < kBlock)
    throw FileError(path, "header",
                    "the file is " + std::to_string(size) +
                        " bytes, shorter than the 512-byte C3D header (truncated?)");
  if (file[1] != 0x50)
    throw FileError(path, "header byte 2",
                    "the key is " + std::to_string(file[1]) +
                        " (expected 80 = 0x50, as in every C3D file): not a C3D file");
  const std::size_t blocks = (size + kBlock - 1) / kBlock;
  const int parameterBlock = file[0];
  if (parameterBlock < 2)
    throw FileError(path, "header byte 1",
                    "the parameter section is said to start at block " +
                        std::to_string(parameterBlock) + " (expected 2 or later)");
  const std::size_t parameterStart = static_cast<std::size_t>(parameterBlock - 1) * kBlock;
  if (parameterStart + 4 > size)
    throw FileError(path, "header byte 1",
                    "the parameter section is said to start at block " +
                        std::to_string(parameterBlock) + ", past the end of the file (" +
                        std::to_string(blocks) + " blocks)");

  Decoder dec;
  switch (file[parameterStart + 3]) {
    case 84:
      dec.processor = Processor::Intel;
      break;
    case 85:
      dec.processor = Processor::Dec;
      break;
    case 86:
      dec.processor = Processor::Mips;
      break;
    default:
      throw FileError(path, placeOf(parameterStart + 3),
                      "the processor type is " + std::to_string(file[parameterStart + 3]) +
                          " (expected 84 Intel, 85 DEC or 86 MIPS)");
  }
  // The header is in the processor's byte order too; words are numbered from 1.
  const auto headerWord = [&](int k) -> int { return dec.u16(&file[2 * (k - 1)]); };
  const auto headerFloat = [&](int k) -> double { return dec.f32(&file[2 * (k - 1)]); };

  // Records may overrun the section size in byte 3 but cannot reach into the point data, so
  // the data start (when it lies after the parameters) bounds the walk; else the file end.
  std::size_t bound = size;
  if (const int headerData = headerWord(9); headerData > parameterBlock) {
    const std::size_t declaredEnd = parameterStart + file[parameterStart + 2] * kBlock;
    const std::size_t dataAt = static_cast<std::size_t>(headerData - 1) * kBlock;
    bound = std::min(size, std::max(declaredEnd, dataAt));
  }
  const Parameters params = parseParameters(path, file, dec, parameterStart, bound);
  const ParameterValues values(file, dec, params);
  const std::string note = params.noteForMissing();

  // Points. The two counts must agree: the frame layout depends on it and there is no way to
  // tell which one is wrong.
  const int headerPoints = headerWord(2);
  int points = headerPoints;
  if (const auto used = values.number("POINT", "USED")) {
    points = clampToInt(*used);
    if (points != headerPoints || *used != std::floor(*used))
      throw FileError(path, values.place("POINT", "USED", "header word 2"),
                      "POINT:USED is " + numberText(*used) + " but the header says " +
                          std::to_string(headerPoints) +
                          " (header word 2); expected them to agree, since they fix the size "
                          "of a frame");
  }
  if (points <= 0)
    throw FileError(path, values.place("POINT", "USED", "header word 2"),
                    "the file has no 3D points (POINT:USED and header word 2 are 0; expected "
                    "at least one marker)");

  double scale = headerFloat(7);
  if (const auto s = values.number("POINT", "SCALE"); s && *s != 0.0 && std::isfinite(*s))
    scale = *s;
  if (scale == 0.0 || !std::isfinite(scale))
    throw FileError(path, values.place("POINT", "SCALE", "header words 7-8"),
                    "POINT:SCALE and header words 7-8 are " + std::to_string(scale) +
                        " (expected a non-zero scale, negative for float storage)");
  const bool floatStorage = scale < 0.0;

  // Lengths: the take is in mm. A missing or blank POINT:UNITS is mm (formats.md: lengths are
  // mm unless a file says otherwise, and the C3D writers that leave it out mean mm); any unit
  // but mm, cm or m is refused, since a guessed scale would make a silently wrong analysis.
  std::string units;
  const auto unitTexts = values.strings("POINT", "UNITS");
  if (unitTexts && !unitTexts->empty()) units = trim(unitTexts->front());
  if (const Parameter* p = params.find("POINT", "UNITS"); p && !unitTexts)
    throw FileError(path, values.place("POINT", "UNITS", ""),
                    "POINT:UNITS is not text (type " + std::to_string(p->type) +
                        "; expected a character parameter: mm, cm or m)");
  double unitFactor = 1.0;
  if (const std::string unit = upper(units); unit == "M")
    unitFactor = 1000.0;
  else if (unit == "CM")
    unitFactor = 10.0;
  else if (!unit.empty() && unit != "MM")
    throw FileError(path, values.place("POINT", "UNITS", ""),
                    "POINT:UNITS is '" + printable(units) +
                        "' (expected mm, cm or m, in any case; a missing or blank POINT:UNITS is "
                        "taken as mm)");

  // Frames: POINT:FRAMES is int16 and wraps past 32767 (read unsigned); longer takes keep
  // the true count in POINT:LONG_FRAMES or TRIAL.
  double frames = std::round(values.number("POINT", "FRAMES").value_or(0.0));
  std::string framesFrom = "POINT:FRAMES";
  const int headerFirst = headerWord(4);
  const int headerLast = headerWord(5);
  if (frames == 0.0 && headerLast >= headerFirst) {
    frames = headerLast - headerFirst + 1;
    framesFrom = "header words 4-5";
  }
  if (const auto longFrames = values.number("POINT", "LONG_FRAMES");
      longFrames && std::isfinite(*longFrames) && *longFrames > frames) {
    frames = std::round(*longFrames);
    framesFrom = "POINT:LONG_FRAMES";
  }
  int firstFrame = headerFirst;
  int lastFrame = headerLast;
  const auto trialStart = values.longNumber("TRIAL", "ACTUAL_START_FIELD");
  const auto trialEnd = values.longNumber("TRIAL", "ACTUAL_END_FIELD");
  if (trialStart && trialEnd && *trialEnd >= *trialStart) {
    if (*trialEnd - *trialStart + 1 > frames) {
      frames = *trialEnd - *trialStart + 1;
      framesFrom = "TRIAL:ACTUAL_START_FIELD..ACTUAL_END_FIELD";
    }
    if (*trialEnd > 65535.0) {
      firstFrame = clampToInt(*trialStart);
      lastFrame = clampToInt(*trialEnd);
    }
  }
  if (!(frames >= 1.0))  // also NaN
    throw FileError(path, values.place("POINT", "FRAMES", "header words 4-5"),
                    "the file has no frames (POINT:FRAMES is 0 and the header's frames are " +
                        std::to_string(headerFirst) + ".." + std::to_string(headerLast) + ")");

  int dataStart = headerWord(9);
  if (const auto d = values.number("POINT", "DATA_START"); d && *d > 0.0)
    dataStart = clampToInt(*d);
  if (dataStart < 2)
    throw FileError(path, values.place("POINT", "DATA_START", "header word 9"),
                    "the point data is said to start at block " + std::to_string(dataStart) +
                        " (POINT:DATA_START, else header word 9; expected 2 or later)" + note);
  const std::size_t dataOffset = static_cast<std::size_t>(dataStart - 1) * kBlock;
  if (dataOffset >= size)
    throw FileError(path, values.place("POINT", "DATA_START", "header word 9"),
                    "the point data is said to start at block " + std::to_string(dataStart) +
                        ", past the end of the file (" + std::to_string(blocks) + " blocks)");

  // Check the size before allocating anything: a corrupt count must not become a huge
  // allocation.
  const int analog = headerWord(3);
  const std::size_t valueBytes = floatStorage ? 4 : 2;
  const std::size_t frameBytes =
      (4 * static_cast<std::size_t>(points) + static_cast<std::size_t>(analog)) * valueBytes;
  const std::size_t available = size - dataOffset;
  const std::size_t completeFrames = available / frameBytes;
  if (frames > static_cast<double>(completeFrames)) {
    const double needed = frames * static_cast<double>(frameBytes);
    throw FileError(path, "frame " + std::to_string(completeFrames),
                    "the file ends in frame " + std::to_string(completeFrames) +
                        " (0-based): " + numberText(frames) + " frames (" + framesFrom + ") of " +
                        std::to_string(frameBytes) + " bytes (" + std::to_string(points) +
                        " points, " + std::to_string(analog) + " analog samples) need " +
                        numberText(needed) + " bytes from block " + std::to_string(dataStart) +
                        ", but the file has only " + std::to_string(available) +
                        " bytes from there, room for " + std::to_string(completeFrames) +
                        " frames (expected the whole take: truncated, or a wrong frame count?)");
  }
  const int frameCount = static_cast<int>(frames);

  double rate = headerFloat(11);
  if (const auto r = values.number("POINT", "RATE"); r && std::isfinite(*r) && *r > 0.0) rate = *r;
  if (!std::isfinite(rate) || rate <= 0.0)
    throw FileError(path, values.place("POINT", "RATE", "header words 11-12"),
                    "the frame rate is " + std::to_string(rate) +
                        " (POINT:RATE, else header words 11-12; expected a positive rate)" + note);

  std::vector<std::string> labels;
  if (auto first = values.strings("POINT", "LABELS")) labels = std::move(*first);
  for (int k = 2;; ++k) {
    const auto more = values.strings("POINT", "LABELS" + std::to_string(k));
    if (!more) break;
    labels.insert(labels.end(), more->begin(), more->end());
  }
  const int labelCount = static_cast<int>(labels.size());
  const std::string labelPlace = values.place("POINT", "LABELS", "POINT:LABELS");
  if (!values.strings("POINT", "LABELS"))
    throw FileError(path, "POINT:LABELS",
                    "the file has no POINT:LABELS (expected a label for each of the " +
                        std::to_string(points) + " points)" + note);
  if (labelCount < points)
    throw FileError(path, labelPlace,
                    "POINT:LABELS has " + std::to_string(labelCount) +
                        " labels but POINT:USED is " + std::to_string(points) +
                        " (expected a label for every point)" + note);
  labels.resize(static_cast<std::size_t>(points));
  std::unordered_map<std::string, int> seen;
  for (int m = 0; m < points; ++m) {
    const std::string& label = labels[static_cast<std::size_t>(m)];
    if (label.empty())
      throw FileError(path, labelPlace,
                      "point " + std::to_string(m) + " has an empty label (expected a name)");
    if (const auto [it, fresh] = seen.emplace(label, m); !fresh)
      throw FileError(path, labelPlace,
                      "label '" + label + "' names both point " + std::to_string(it->second) +
                          " and point " + std::to_string(m) + " (expected unique labels)");
  }

  Take take;
  take.source = path.string();
  take.rateHz = rate;
  take.markerNames = std::move(labels);
  take.positionsMm.resize(frameCount, 3 * points);
  if (residualWords) residualWords->resize(frameCount, points);
  const auto absScale = static_cast<float>(std::abs(scale));
  const unsigned char* data = file.data() + dataOffset;
  long nonFinite = 0;
  switch (dec.processor) {
    case Processor::Intel:
      nonFinite = decodePoints<Processor::Intel>(floatStorage, data, frameBytes, absScale,
                                                 unitFactor, take, residualWords);
      break;
    case Processor::Dec:
      nonFinite = decodePoints<Processor::Dec>(floatStorage, data, frameBytes, absScale, unitFactor,
                                               take, residualWords);
      break;
    case Processor::Mips:
      nonFinite = decodePoints<Processor::Mips>(floatStorage, data, frameBytes, absScale,
                                                unitFactor, take, residualWords);
      break;
  }

  if (info) {
    info->processor = dec.processor == Processor::Intel ? "Intel"
                      : dec.processor == Processor::Dec ? "DEC"
                                                        : "MIPS";
    info->floatStorage = floatStorage;
    info->pointScale = scale;
    info->pointsUsed = points;
    info->labelCount = labelCount;
    info->frames = frameCount;
    info->firstFrame = firstFrame;
    info->lastFrame = lastFrame;
    info->rateHz = rate;
    info->analogSamplesPerFrame = analog;
    info->parameterBlock = parameterBlock;
    info->dataStartBlock = dataStart;
    info->units = units;
    info->nonFiniteSamples = nonFinite;
  }
  return take;
}

}  // namespace markerlab
