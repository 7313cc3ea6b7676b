#include "c3d_writer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "atomic_file.h"
#include "file_error.h"

namespace markerlab {
namespace {

constexpr std::size_t kBlock = 512;
constexpr int kMaxLabelsPerParameter = 255;  // a dimension is one byte

// Little-endian (Intel) appends.
void putU8(std::string& out, int v) { out.push_back(static_cast<char>(v & 0xFF)); }
void putU16(std::string& out, unsigned v) {
  putU8(out, static_cast<int>(v & 0xFF));
  putU8(out, static_cast<int>((v >> 8) & 0xFF));
}
void putF32(std::string& out, float v) {
  const auto bits = std::bit_cast<std::uint32_t>(v);
  putU16(out, bits & 0xFFFF);
  putU16(out, bits >> 16);
}

// The parameter section, record by record. Every record's next-record offset counts from the
// offset field itself; the last record's is 0 and the section is padded with zeros, so that
// both conventions of ending the list (zero offset, zero name length) hold.
class ParameterWriter {
 public:
  void group(int id, const std::string& name) {
    startRecord(name, -id);
    const std::size_t offsetField = out_.size();
    putU16(out_, 0);
    putU8(out_, 0);  // no description
    finish(offsetField);
  }
  void int16s(int group, const std::string& name, const std::vector<unsigned>& values,
              bool scalar = false) {
    std::vector<int> dims;
    if (!scalar) dims.push_back(static_cast<int>(values.size()));
    const std::size_t offsetField = header(group, name, 2, dims);
    for (unsigned v : values) putU16(out_, v);
    end(offsetField);
  }
  void float32(int group, const std::string& name, float value) {
    const std::size_t offsetField = header(group, name, 4, {});
    putF32(out_, value);
    end(offsetField);
  }
  // A char array [width, count] (count 0: a single string [width]).
  void strings(int group, const std::string& name, const std::vector<std::string>& values,
               bool single = false) {
    std::size_t width = 1;
    for (const std::string& v : values) width = std::max(width, v.size());
    std::vector<int> dims{static_cast<int>(width)};
    if (!single) dims.push_back(static_cast<int>(values.size()));
    const std::size_t offsetField = header(group, name, -1, dims);
    for (const std::string& v : values) {
      out_ += v;
      out_.append(width - v.size(), ' ');
    }
    end(offsetField);
  }
  // The section with its 4-byte header, padded to whole blocks.
  std::string section() {
    if (lastOffsetField_) {  // the last record says so
      out_[*lastOffsetField_] = 0;
      out_[*lastOffsetField_ + 1] = 0;
    }
    std::string s;
    const std::size_t blocks = (4 + out_.size() + 2 + kBlock - 1) / kBlock;
    putU8(s, 1);
    putU8(s, 0x50);
    putU8(s, static_cast<int>(std::min<std::size_t>(blocks, 255)));
    putU8(s, 84);  // Intel
    s += out_;
    s.resize(blocks * kBlock, '\0');
    return s;
  }

 private:
  void startRecord(const std::string& name, int id) {
    putU8(out_, static_cast<int>(name.size()));
    putU8(out_, id);
    out_ += name;
  }
  std::size_t header(int group, const std::string& name, int type, const std::vector<int>& dims) {
    startRecord(name, group);
    const std::size_t offsetField = out_.size();
    putU16(out_, 0);
    putU8(out_, type);
    putU8(out_, static_cast<int>(dims.size()));
    for (int d : dims) putU8(out_, d);
    return offsetField;
  }
  void end(std::size_t offsetField) {
    putU8(out_, 0);  // no description
    finish(offsetField);
  }
  void finish(std::size_t offsetField) {
    const std::size_t offset = out_.size() - offsetField;
    out_[offsetField] = static_cast<char>(offset & 0xFF);
    out_[offsetField + 1] = static_cast<char>((offset >> 8) & 0xFF);
    lastOffsetField_ = offsetField;
  }

  std::string out_;
  std::optional<std::size_t> lastOffsetField_;
};

// The header and the parameter section: the file up to the point data. Throws FileError for a
// take that C3D cannot hold (see c3dBytes).
std::string c3dHead(const Take& take, const std::filesystem::path& path) {
  const int points = take.markerCount();
  const long long frames = take.positionsMm.rows();
  if (points == 0) throw FileError(path, "", "cannot write a take without markers as C3D");
  if (points > 65535)
    throw FileError(path, "",
                    "cannot write " + std::to_string(points) +
                        " markers as C3D (POINT:USED holds at most 65535)");
  if (take.positionsMm.cols() != 3 * points)
    throw FileError(path, "",
                    "cannot write a take with " + std::to_string(points) + " marker names but " +
                        std::to_string(take.positionsMm.cols()) + " columns (expected 3 per marker)");
  if (frames == 0) throw FileError(path, "", "cannot write a take without frames as C3D");
  if (frames > 0x7FFFFFFF)
    throw FileError(path, "", "cannot write " + std::to_string(frames) + " frames as C3D");
  if (!std::isfinite(take.rateHz) || take.rateHz <= 0.0)
    throw FileError(path, "",
                    "cannot write frame rate " + std::to_string(take.rateHz) +
                        " as C3D (expected a positive rate)");
  for (int m = 0; m < points; ++m) {
    const std::string& name = take.markerNames[static_cast<std::size_t>(m)];
    if (name.empty() || name.size() > 255 || name.back() == ' ')
      throw FileError(path, "",
                      "cannot write the label '" + name + "' of marker " + std::to_string(m) +
                          " as C3D (expected 1 to 255 characters, no trailing space)");
  }

  const unsigned shortFrames = static_cast<unsigned>(std::min<long long>(frames, 65535));
  const auto rate = static_cast<float>(take.rateHz);
  // The section is written twice: DATA_START depends on its size, which does not depend on
  // DATA_START's value.
  const auto parameters = [&](unsigned dataStart) {
    ParameterWriter w;
    w.group(1, "POINT");
    w.int16s(1, "USED", {static_cast<unsigned>(points)}, true);
    w.float32(1, "SCALE", -1.0f);
    w.float32(1, "RATE", rate);
    w.int16s(1, "DATA_START", {dataStart}, true);
    w.int16s(1, "FRAMES", {shortFrames}, true);
    if (frames > 65535) w.float32(1, "LONG_FRAMES", static_cast<float>(frames));
    w.strings(1, "UNITS", {"mm"}, true);
    for (int first = 0, k = 1; first < points; first += kMaxLabelsPerParameter, ++k) {
      const auto begin = take.markerNames.begin() + first;
      const auto stop = take.markerNames.begin() + std::min(points, first + kMaxLabelsPerParameter);
      w.strings(1, k == 1 ? "LABELS" : "LABELS" + std::to_string(k),
                std::vector<std::string>(begin, stop));
    }
    w.group(2, "ANALOG");
    w.int16s(2, "USED", {0}, true);
    w.float32(2, "RATE", rate);
    w.group(3, "TRIAL");
    const auto last = static_cast<unsigned long long>(frames);
    w.int16s(3, "ACTUAL_START_FIELD", {1, 0});
    w.int16s(3, "ACTUAL_END_FIELD",
             {static_cast<unsigned>(last & 0xFFFF), static_cast<unsigned>(last >> 16)});
    return w.section();
  };
  const std::size_t parameterBlocks = parameters(0).size() / kBlock;
  const std::size_t dataStart = 2 + parameterBlocks;
  if (dataStart > 65535)
    throw FileError(path, "", "the labels are too many for a C3D parameter section");
  const std::string section = parameters(static_cast<unsigned>(dataStart));

  std::string out;
  out.reserve(kBlock + section.size());
  // Header, words numbered from 1.
  putU8(out, 2);     // word 1: the parameter section's block
  putU8(out, 0x50);  //         and the key
  putU16(out, static_cast<unsigned>(points));  // 2
  putU16(out, 0);                              // 3 analog samples per frame
  putU16(out, 1);                              // 4 first frame
  putU16(out, shortFrames);                    // 5 last frame
  putU16(out, 0);                              // 6 maximum interpolation gap
  putF32(out, -1.0f);                          // 7-8 POINT:SCALE: float storage
  putU16(out, static_cast<unsigned>(dataStart));  // 9
  putU16(out, 0);                                 // 10 analog samples per channel
  putF32(out, rate);                              // 11-12
  out.resize(kBlock, '\0');
  out += section;
  return out;
}

// Frame f's points, 16 bytes each.
void appendFrame(const Take& take, long long f, std::string& out) {
  const double* row = take.positionsMm.data() + f * take.positionsMm.cols();
  for (int m = 0; m < take.markerCount(); ++m) {
    const double x = row[3 * m], y = row[3 * m + 1], z = row[3 * m + 2];
    const auto fx = static_cast<float>(x), fy = static_cast<float>(y), fz = static_cast<float>(z);
    // A coordinate past float range would read back as a gap anyway: write it as one.
    const bool valid = std::isfinite(fx) && std::isfinite(fy) && std::isfinite(fz);
    putF32(out, valid ? fx : 0.0f);
    putF32(out, valid ? fy : 0.0f);
    putF32(out, valid ? fz : 0.0f);
    putF32(out, valid ? 0.0f : -1.0f);
  }
}

// The zeros after the point data that end the file with a whole block.
std::size_t paddingAfter(const std::string& head, const Take& take) {
  const std::size_t size =
      head.size() + static_cast<std::size_t>(take.positionsMm.rows()) * take.markerCount() * 16;
  return (size + kBlock - 1) / kBlock * kBlock - size;
}

}  // namespace

std::string c3dBytes(const Take& take, const std::filesystem::path& path) {
  std::string out = c3dHead(take, path);
  const std::size_t padding = paddingAfter(out, take);
  out.reserve(out.size() +
              static_cast<std::size_t>(take.positionsMm.rows()) * take.markerCount() * 16 +
              padding);
  for (long long f = 0; f < take.positionsMm.rows(); ++f) appendFrame(take, f, out);
  out.append(padding, '\0');
  return out;
}

void writeC3d(const std::filesystem::path& path, const Take& take) {
  // The head first: a take C3D cannot hold leaves nothing behind, not even a temporary file.
  std::string head = c3dHead(take, path);
  const std::size_t padding = paddingAfter(head, take);
  const long long frames = take.positionsMm.rows();  // at least 1 (c3dHead)
  writeRowsAtomically(path, std::move(head), frames, [&](long long f, std::string& text) {
    appendFrame(take, f, text);
    if (f + 1 == frames) text.append(padding, '\0');
  });
}

}  // namespace markerlab
