#include "trc_take.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "atomic_file.h"
#include "file_error.h"
#include "frame_rows.h"
#include "text_util.h"

namespace markerlab {
namespace {

namespace fs = std::filesystem;
using text_util::parseDouble;
using text_util::trim;

std::string place(std::size_t line, std::size_t column) {
  return "line " + std::to_string(line) + " column " + std::to_string(column);
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

// The number of the header's key `key` (line 2 names the keys, line 3 holds the values).
struct HeaderValues {
  std::vector<std::string_view> keys, values;
  std::size_t valueLine = 3;

  std::optional<std::size_t> column(std::string_view key) const {
    for (std::size_t c = 0; c < keys.size(); ++c)
      if (lower(trim(keys[c])) == lower(key)) return c;
    return std::nullopt;
  }
  std::string_view text(const fs::path& path, std::string_view key) const {
    const auto c = column(key);
    if (!c)
      throw FileError(path, "line 2",
                      "the header has no '" + std::string(key) +
                          "' (expected DataRate, CameraRate, NumFrames, NumMarkers, Units, ...)");
    if (*c >= values.size() || trim(values[*c]).empty())
      throw FileError(path, place(valueLine, *c + 1),
                      "no value for '" + std::string(key) + "' (expected one under each key)");
    return trim(values[*c]);
  }
  double number(const fs::path& path, std::string_view key) const {
    const std::string_view t = text(path, key);
    double v = 0;
    if (!parseDouble(t, v))
      throw FileError(path, place(valueLine, *column(key) + 1),
                      "expected a number for '" + std::string(key) + "', found '" +
                          std::string(t) + "'");
    return v;
  }
};

}  // namespace

Take readTrcTake(const fs::path& path) {
  text_util::LineReader lines(path, "TRC");
  if (lines.fileEmpty()) throw FileError(path, "", "the file is empty (expected a TRC header)");
  // The five header lines, kept as strings: the reader's next line may reuse their memory.
  std::vector<std::string> head;
  std::string_view raw;
  while (head.size() < 5 && lines.next(raw)) head.emplace_back(raw);
  if (head.empty() || !trim(head[0]).starts_with("PathFileType"))
    throw FileError(path, "line 1",
                    "expected 'PathFileType' (the first line of a TRC file), found '" +
                        (head.empty() ? std::string() : head[0].substr(0, 40)) + "'");
  if (head.size() < 5)
    throw FileError(path, "line " + std::to_string(head.size() + 1),
                    "the file ends in the header (expected 5 header lines: PathFileType, the "
                    "keys, their values, the marker names and the X/Y/Z columns)");
  HeaderValues header;
  header.keys = text_util::splitCells(head[1], '\t');
  header.values = text_util::splitCells(head[2], '\t');

  const double rate = header.number(path, "DataRate");
  if (rate <= 0.0)
    throw FileError(path, place(3, *header.column("DataRate") + 1),
                    "expected a positive DataRate, found " + std::string(header.text(path, "DataRate")));
  const double numFrames = header.number(path, "NumFrames");
  const double numMarkers = header.number(path, "NumMarkers");
  for (const auto& [key, v] : {std::pair<const char*, double>{"NumFrames", numFrames},
                               {"NumMarkers", numMarkers}})
    if (v < 0.0 || v != std::floor(v) || v > 1e9)
      throw FileError(path, place(3, *header.column(key) + 1),
                      std::string("expected a whole number >= 0 for '") + key + "', found '" +
                          std::string(header.text(path, key)) + "'");
  const std::string units = lower(header.text(path, "Units"));
  double factor = 1.0;
  if (units == "m")
    factor = 1000.0;
  else if (units == "cm")
    factor = 10.0;
  else if (units != "mm")
    throw FileError(path, place(3, *header.column("Units") + 1),
                    "unknown Units '" + std::string(header.text(path, "Units")) +
                        "' (expected mm, cm or m)");

  // Line 4: "Frame#", "Time", then a name every third column.
  const std::vector<std::string_view> nameCells = text_util::splitCells(head[3], '\t');
  if (nameCells.size() < 2 || trim(nameCells[0]) != "Frame#" || trim(nameCells[1]) != "Time")
    throw FileError(path, place(4, 1), "expected 'Frame#<tab>Time' and then the marker names");
  Take take;
  take.source = path.string();
  take.rateHz = rate;
  std::unordered_map<std::string, std::size_t> columnOf;
  for (std::size_t c = 2; c < nameCells.size(); ++c) {
    const std::string_view name = trim(nameCells[c]);
    if (name.empty()) continue;
    if ((c - 2) % 3 != 0)
      throw FileError(path, place(4, c + 1),
                      "marker name '" + std::string(name) +
                          "' is not at the start of an X/Y/Z column triple (expected names in "
                          "columns 3, 6, 9, ...)");
    if ((c - 2) / 3 != take.markerNames.size())
      throw FileError(path, place(4, c + 1),
                      "marker name '" + std::string(name) + "' follows an unnamed marker");
    if (const auto [it, fresh] = columnOf.emplace(std::string(name), c + 1); !fresh)
      throw FileError(path, place(4, c + 1),
                      "marker '" + std::string(name) + "' appears twice (also at column " +
                          std::to_string(it->second) + "; expected unique names)");
    take.markerNames.emplace_back(name);
  }
  const std::size_t markers = take.markerNames.size();
  if (markers == 0) throw FileError(path, place(4, 3), "the file names no markers");
  if (static_cast<double>(markers) != numMarkers)
    throw FileError(path, place(4, 3),
                    "line 4 names " + std::to_string(markers) + " markers but NumMarkers is " +
                        std::string(header.text(path, "NumMarkers")));

  const std::size_t columns = 3 * markers;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FrameRows rows(take.positionsMm, static_cast<Eigen::Index>(columns));
  std::size_t frames = 0;
  // Line 5 holds the X1 Y1 Z1 ... captions; data follows, after an optional empty line.
  while (lines.next(raw)) {
    if (trim(raw).empty()) continue;
    const std::size_t lineNumber = lines.lineNumber();
    const std::vector<std::string_view> cells = text_util::splitCells(raw, '\t');
    // Writers drop the trailing cells of missing markers, and some add a trailing tab.
    std::size_t used = cells.size();
    while (used > 2 + columns && trim(cells[used - 1]).empty()) --used;
    if (used > 2 + columns)
      throw FileError(path, place(lineNumber, 2 + columns + 1),
                      "the row has " + std::to_string(used) + " cells, more than the " +
                          std::to_string(2 + columns) + " of Frame#, Time and " +
                          std::to_string(markers) + " markers");
    double frameNumber = 0, time = 0;
    if (!parseDouble(trim(cells[0]), frameNumber))
      throw FileError(path, place(lineNumber, 1),
                      "expected a frame number, found '" + std::string(cells[0]) + "'");
    if (cells.size() < 2 || !parseDouble(trim(cells[1]), time))
      throw FileError(path, place(lineNumber, 2),
                      "expected a time, found '" +
                          std::string(cells.size() < 2 ? "" : cells[1]) + "'");
    if (static_cast<double>(frames) >= numFrames)
      throw FileError(path, place(lineNumber, 1),
                      "more data rows than NumFrames " + std::string(header.text(path, "NumFrames")));
    double* row = rows.append();
    std::fill(row, row + columns, nan);
    for (std::size_t c = 2; c < used; ++c) {
      const std::string_view cell = trim(cells[c]);
      double v = nan;
      if (!cell.empty() && !text_util::isNanText(cell) && !parseDouble(cell, v))
        throw FileError(path, place(lineNumber, c + 1),
                        "expected a number, found '" + std::string(cell) + "' (marker '" +
                            take.markerNames[(c - 2) / 3] + "'; empty for a missing sample)");
      row[c - 2] = v * factor;
    }
    for (std::size_t m = 0; m < columns; m += 3) {
      double* xyz = row + m;
      if (std::isnan(xyz[0]) || std::isnan(xyz[1]) || std::isnan(xyz[2]))
        xyz[0] = xyz[1] = xyz[2] = nan;
    }
    ++frames;
  }
  if (static_cast<double>(frames) != numFrames)
    throw FileError(path, "line " + std::to_string(lines.lineNumber() + 1),
                    "the file has " + std::to_string(frames) + " data rows but NumFrames is " +
                        std::string(header.text(path, "NumFrames")) + " (truncated?)");
  rows.finish();
  return take;
}

void writeTrcTake(const fs::path& path, const Take& take) {
  using text_util::appendNumber;
  const int markers = take.markerCount();
  if (take.positionsMm.cols() != 3 * markers)
    throw FileError(path, "",
                    "cannot write a take with " + std::to_string(markers) + " marker names but " +
                        std::to_string(take.positionsMm.cols()) + " columns (expected 3 per marker)");
  if (markers == 0) throw FileError(path, "", "cannot write a take without markers as TRC");
  if (!std::isfinite(take.rateHz) || take.rateHz <= 0.0)
    throw FileError(path, "",
                    "cannot write frame rate " + std::to_string(take.rateHz) +
                        " as TRC (expected a positive rate)");
  for (const std::string& name : take.markerNames)
    if (name.empty() || name.find_first_of("\t\r\n") != std::string::npos ||
        trim(name) != name)
      throw FileError(path, "",
                      "cannot write marker name '" + name +
                          "' as a TRC column (expected a non-empty name without tabs, line "
                          "breaks or surrounding spaces)");
  const long long frames = take.positionsMm.rows();
  std::string rate;
  appendNumber(rate, take.rateHz);
  std::string out;
  out += "PathFileType\t4\t(X/Y/Z)\t" + path.filename().string() + "\n";
  out += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
         "\tOrigNumFrames\n";
  out += rate + "\t" + rate + "\t" + std::to_string(frames) + "\t" + std::to_string(markers) +
         "\tmm\t" + rate + "\t1\t" + std::to_string(frames) + "\n";
  out += "Frame#\tTime";
  for (const std::string& name : take.markerNames) out += "\t" + name + "\t\t";
  out += "\n\t";
  for (int m = 1; m <= markers; ++m) {
    const std::string k = std::to_string(m);
    out += "\tX" + k + "\tY" + k + "\tZ" + k;
  }
  out += "\n\n";
  writeRowsAtomically(path, std::move(out), frames, [&](long long f, std::string& text) {
    text += std::to_string(f + 1);
    text += '\t';
    appendNumber(text, static_cast<double>(f) / take.rateHz);
    for (Eigen::Index c = 0; c < take.positionsMm.cols(); ++c) {
      text += '\t';
      if (const double v = take.positionsMm(f, c); std::isfinite(v)) appendNumber(text, v);
    }
    text += '\n';
  });
}

}  // namespace markerlab
