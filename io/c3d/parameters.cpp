#include "io/c3d/parameters.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <utility>

#include "io/file_error.h"
#include "io/text_util.h"

namespace markerlab::c3d {

namespace fs = std::filesystem;

std::string placeOf(std::size_t offset) {
  return "parameter block " + std::to_string(offset / kBlock + 1) + " byte " +
         std::to_string(offset % kBlock + 1);
}

namespace {

bool isPadding(char c) {
  return c == ' ' || c == '\0' || c == '\t';
}

bool printableName(const std::string& name) {
  return std::all_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u >= 0x20 && u < 0x7F) || u == 0;  // NUL padding is trimmed later
  });
}

// Where the record after this one can start at the earliest (minimal), and where it starts
// if the description length is right (content). Both are past the record's start.
struct RecordEnds {
  std::size_t minimal = 0;
  std::size_t content = 0;
};

// One pass over the records; each step reads one record and says where the next one is, or
// that the list ends there.
class ParameterWalk {
 public:
  ParameterWalk(const fs::path& path, const Bytes& file, const Decoder& dec, std::size_t bound)
      : path_(path), file_(file), dec_(dec), bound_(bound) {}

  std::optional<std::size_t> record(std::size_t pos);
  Parameters finish();

 private:
  void stop(std::size_t at, const std::string& why) { out_.endNote = placeOf(at) + ": " + why; }
  std::optional<RecordEnds> groupRecord(std::size_t pos, std::size_t offsetField, int groupId,
                                        const std::string& name);
  std::optional<RecordEnds> parameterRecord(std::size_t pos, std::size_t offsetField, int groupId,
                                            const std::string& name);
  [[noreturn]] void backwardOffset(std::size_t offsetField, int groupId, const std::string& name,
                                   int offset) const;

  const fs::path& path_;
  const Bytes& file_;
  const Decoder& dec_;
  const std::size_t bound_;
  Parameters out_;
  std::vector<std::pair<int, std::string>> groups_;
};

std::optional<std::size_t> ParameterWalk::record(std::size_t pos) {
  if (pos + 2 > bound_) {
    stop(pos, "reached the end of the parameter section without an end marker");
    return std::nullopt;
  }
  const auto nameLength = static_cast<std::int8_t>(file_[pos]);
  if (nameLength == 0) return std::nullopt;  // the documented end marker
  const auto groupId = static_cast<std::int8_t>(file_[pos + 1]);
  const std::size_t n = static_cast<std::size_t>(std::abs(static_cast<int>(nameLength)));
  const std::size_t offsetField = pos + 2 + n;
  if (offsetField + 2 > bound_) {
    stop(pos, "a record runs past the end of the parameter section");
    return std::nullopt;
  }
  std::string name(reinterpret_cast<const char*>(&file_[pos + 2]), n);
  if (name[0] == '\0' || name[0] == ' ') {
    stop(pos, "a record with an empty name ends the list");
    return std::nullopt;
  }
  if (!printableName(name)) {
    stop(pos, "a record name has unprintable characters (not a parameter record)");
    return std::nullopt;
  }
  name = text_util::upper(trimRight(std::move(name)));
  if (groupId == 0) {
    stop(pos, "record '" + name + "' has group id 0 (expected non-zero)");
    return std::nullopt;
  }
  const std::int16_t offset = dec_.i16(&file_[offsetField]);
  const std::optional<RecordEnds> ends = groupId < 0
                                             ? groupRecord(pos, offsetField, groupId, name)
                                             : parameterRecord(pos, offsetField, groupId, name);
  if (!ends) return std::nullopt;
  if (offset == 0) return std::nullopt;  // the documented "last record"
  if (offset < 0) backwardOffset(offsetField, groupId, name, offset);
  const std::size_t next = offsetField + static_cast<std::size_t>(offset);
  // An offset that lands inside the record or outside the section disagrees with the
  // record's contents (the MIPS files of c3d.org sample02 have a byte-swapped one):
  // the contents are then the better guide.
  if (next < ends->minimal || next + 2 > bound_) return ends->content;
  return next;
}

std::optional<RecordEnds> ParameterWalk::groupRecord(std::size_t pos, std::size_t offsetField,
                                                     int groupId, const std::string& name) {
  RecordEnds ends;
  ends.minimal = offsetField + 3;
  if (ends.minimal > bound_) {
    stop(pos, "group record '" + name + "' runs past the end of the parameter section");
    return std::nullopt;
  }
  ends.content = ends.minimal + file_[offsetField + 2];
  groups_.emplace_back(-groupId, name);
  return ends;
}

std::optional<RecordEnds> ParameterWalk::parameterRecord(std::size_t pos, std::size_t offsetField,
                                                         int groupId, const std::string& name) {
  const std::size_t typeAt = offsetField + 2;
  if (typeAt + 2 > bound_) {
    stop(pos, "parameter record '" + name + "' runs past the end of the parameter section");
    return std::nullopt;
  }
  const int type = static_cast<std::int8_t>(file_[typeAt]);
  const std::size_t rank = file_[typeAt + 1];
  if (type != -1 && type != 1 && type != 2 && type != 4) {
    stop(typeAt,
         "parameter '" + name + "' has type " + std::to_string(type) + " (expected -1, 1, 2 or 4)");
    return std::nullopt;
  }
  if (rank > 7) {
    stop(typeAt + 1, "parameter '" + name + "' has " + std::to_string(rank) +
                         " dimensions (expected at most 7)");
    return std::nullopt;
  }
  const std::size_t dimsAt = typeAt + 2;
  if (dimsAt + rank > bound_) {
    stop(pos, "parameter record '" + name + "' runs past the end of the parameter section");
    return std::nullopt;
  }
  Parameter p;
  p.groupId = groupId;
  p.name = name;
  p.type = type;
  p.elements = 1;
  for (std::size_t d = 0; d < rank; ++d) {
    p.dims.push_back(file_[dimsAt + d]);
    p.elements *= p.dims.back();  // at most 255^7: no overflow in 64 bits
  }
  p.data = dimsAt + rank;
  const std::size_t dataSize = p.elements * static_cast<std::size_t>(std::abs(type));
  if (dataSize > bound_ || p.data + dataSize + 1 > bound_) {
    stop(pos, "the values of parameter '" + name + "' (" + std::to_string(dataSize) +
                  " bytes) run past the end of the parameter section");
    return std::nullopt;
  }
  RecordEnds ends;
  ends.minimal = p.data + dataSize + 1;
  ends.content = ends.minimal + file_[p.data + dataSize];
  out_.list.push_back(std::move(p));
  return ends;
}

void ParameterWalk::backwardOffset(std::size_t offsetField, int groupId, const std::string& name,
                                   int offset) const {
  std::string record = name;
  for (const auto& [id, groupName] : groups_)
    if (groupId > 0 && id == groupId) {
      record = groupName + ":" + name;
      break;
    }
  throw FileError(path_, placeOf(offsetField),
                  "record '" + record + "' has next-record offset " + std::to_string(offset) +
                      ", pointing back into the parameter section (expected a positive "
                      "offset, or 0 for the last record)");
}

Parameters ParameterWalk::finish() {
  for (Parameter& p : out_.list)
    for (const auto& [id, name] : groups_)
      if (id == p.groupId) {
        p.group = name;
        break;
      }
  return std::move(out_);
}

}  // namespace

std::string trimRight(std::string s) {
  while (!s.empty() && isPadding(s.back())) s.pop_back();
  return s;
}

std::string trimBoth(std::string s) {
  s = trimRight(std::move(s));
  std::size_t first = 0;
  while (first < s.size() && isPadding(s[first])) ++first;
  return s.substr(first);
}

const Parameter* Parameters::find(std::string_view group, std::string_view name) const {
  for (const Parameter& p : list)
    if (p.group == group && p.name == name) return &p;
  return nullptr;
}

Parameters parseParameters(const fs::path& path, const Bytes& file, const Decoder& dec,
                           std::size_t start, std::size_t bound) {
  ParameterWalk walk(path, file, dec, bound);
  std::optional<std::size_t> pos = start + 4;
  while (pos) pos = walk.record(*pos);
  return walk.finish();
}

std::string ParameterValues::place(std::string_view group, std::string_view name,
                                   const std::string& fallback) const {
  const Parameter* p = params_.find(group, name);
  return p ? placeOf(p->data) + " (" + std::string(group) + ":" + std::string(name) + ")"
           : fallback;
}

std::optional<double> ParameterValues::number(std::string_view group, std::string_view name) const {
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

std::optional<double> ParameterValues::longNumber(std::string_view group,
                                                  std::string_view name) const {
  const Parameter* p = params_.find(group, name);
  if (!p || p->elements == 0) return std::nullopt;
  if (p->type != 2) return number(group, name);
  const unsigned char* b = &file_[p->data];
  double value = dec_.u16(b);
  if (p->elements >= 2) value += 65536.0 * dec_.u16(b + 2);
  return value;
}

std::optional<std::vector<std::string>> ParameterValues::strings(std::string_view group,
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

}  // namespace markerlab::c3d
