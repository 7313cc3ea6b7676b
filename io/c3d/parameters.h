#pragma once
// The C3D parameter section: group and parameter records, and typed access to their values.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/c3d/bytes.h"

namespace markerlab::c3d {

// "parameter block B byte N" (both from 1) for a file offset, as a hex viewer user counts.
std::string placeOf(std::size_t offset);

// Blanks, tabs and NULs (C3D pads text with either) removed at the end, or at both ends.
std::string trimRight(std::string s);
std::string trimBoth(std::string s);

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

  const Parameter* find(std::string_view group, std::string_view name) const;
  std::string noteForMissing() const {
    return endNote.empty() ? "" : " (the parameter list ended early: " + endNote + ")";
  }
};

// Walks the group and parameter records from `start` (the section's first byte). The walk
// only ever moves forward and stays below `bound`, so no file can make it loop or read outside
// the buffer. Garbage where a record was expected ends the list (recorded in endNote) rather
// than failing: real files end their lists in odd ways (c3d.org sample18), and the parameters
// read so far are usually enough. Throws FileError for a next-record offset pointing back.
Parameters parseParameters(const std::filesystem::path& path, const Bytes& file, const Decoder& dec,
                           std::size_t start, std::size_t bound);

// Reads parameter values with the file's byte order; every read is inside the record that
// parseParameters checked against the buffer.
class ParameterValues {
 public:
  ParameterValues(const Bytes& file, const Decoder& dec, const Parameters& params)
      : file_(file), dec_(dec), params_(params) {}

  const Parameters& parameters() const { return params_; }

  // Where to point the user: the parameter's value when it exists, else the header field
  // that stood in for it.
  std::string place(std::string_view group, std::string_view name,
                    const std::string& fallback) const;

  // The first value as a number; integers as unsigned 16 bits, since counts and block numbers
  // past 32767 are stored in int16 parameters by real writers.
  std::optional<double> number(std::string_view group, std::string_view name) const;

  // A 32-bit frame number kept as two 16-bit words, low word first (TRIAL:ACTUAL_*_FIELD;
  // the order checked against c3d.org sample04).
  std::optional<double> longNumber(std::string_view group, std::string_view name) const;

  // A char array [width, count...] as strings with trailing blanks removed.
  std::optional<std::vector<std::string>> strings(std::string_view group,
                                                  std::string_view name) const;

 private:
  const Bytes& file_;
  const Decoder& dec_;
  const Parameters& params_;
};

}  // namespace markerlab::c3d
