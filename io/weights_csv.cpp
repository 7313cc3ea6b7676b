#include "weights_csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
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

std::string_view trimmed(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

void splitCells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  for (;;) {
    const std::size_t comma = line.find(',');
    cells.push_back(trimmed(line.substr(0, comma)));
    if (comma == std::string_view::npos) return;
    line.remove_prefix(comma + 1);
  }
}

std::string place(std::size_t line, std::size_t column) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::string quoted(std::string_view cell) {
  return cell.empty() ? "an empty cell" : text_util::quoted(cell);
}

bool parseFinite(std::string_view cell, double& value) {
  // from_chars rejects the '+' that some spreadsheets write.
  if (cell.size() > 1 && cell[0] == '+' && cell[1] != '-') cell.remove_prefix(1);
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

bool parseFrame(std::string_view cell, int& frame) {
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, frame);
  return ec == std::errc() && ptr == end && frame >= 0;
}

}  // namespace

WeightTable readWeightsCsv(const std::filesystem::path& path) {
  // A MiB of lines at a time into a row-major matrix that grows by realloc (the take readers'
  // way): a long table's text is never held whole, nor its values twice while reading.
  text_util::LineReader lines(path, "weights CSV");
  WeightTable table;
  FrameMatrix rowMajor;
  std::optional<FrameRows> rows;
  std::vector<std::string_view> cells;
  std::string_view raw;
  while (lines.next(raw)) {
    const std::size_t line = lines.lineNumber();
    if (!rows) {
      if (trimmed(raw).empty())
        throw FileError(path, "line " + std::to_string(line),
                        "empty header, expected 'frame,<shape>,...'");
      splitCells(raw, cells);
      if (cells[0] != "frame")
        throw FileError(path, place(line, 1), "expected 'frame', found " + quoted(cells[0]));
      if (cells.size() < 2)
        throw FileError(path, "line " + std::to_string(line),
                        "expected at least one shape column after 'frame'");
      std::unordered_map<std::string_view, std::size_t> columnOf;
      for (std::size_t c = 1; c < cells.size(); ++c) {
        if (cells[c].empty()) throw FileError(path, place(line, c + 1), "empty shape name");
        const auto [it, inserted] = columnOf.emplace(cells[c], c + 1);
        if (!inserted)
          throw FileError(path, place(line, c + 1),
                          "duplicate shape name " + quoted(cells[c]) + " (also column " +
                              std::to_string(it->second) + ")");
        table.shapeNames.emplace_back(cells[c]);
      }
      rows.emplace(rowMajor, static_cast<Eigen::Index>(table.shapeNames.size()));
      continue;
    }

    // Spreadsheets and editors leave blank lines at the end; they hold no frame.
    if (trimmed(raw).empty()) continue;
    splitCells(raw, cells);
    const std::size_t expected = table.shapeNames.size() + 1;
    if (cells.size() != expected)
      throw FileError(path, "line " + std::to_string(line),
                      "expected " + std::to_string(expected) + " cells (frame and " +
                          std::to_string(expected - 1) + " shapes), found " +
                          std::to_string(cells.size()));
    int frame = 0;
    if (!parseFrame(cells[0], frame))
      throw FileError(path, place(line, 1),
                      "expected a non-negative integer frame index, found " + quoted(cells[0]));
    if (!table.frames.empty() && frame <= table.frames.back())
      throw FileError(path, place(line, 1),
                      "frame " + std::to_string(frame) + " after frame " +
                          std::to_string(table.frames.back()) + ": frames must increase strictly");
    table.frames.push_back(frame);
    double* row = rows->append();
    for (std::size_t c = 1; c < cells.size(); ++c)
      if (!parseFinite(cells[c], row[c - 1]))
        throw FileError(path, place(line, c + 1),
                        "expected a number (weight of '" + table.shapeNames[c - 1] + "'), found " +
                            quoted(cells[c]));
  }
  if (!rows) throw FileError(path, "line 1", "empty header, expected 'frame,<shape>,...'");
  rows->finish();
  table.values = rowMajor;
  return table;
}

void writeWeightsCsv(const std::filesystem::path& path, const WeightTable& weights) {
  const auto shapes = static_cast<Eigen::Index>(weights.shapeNames.size());
  const auto frames = static_cast<Eigen::Index>(weights.frames.size());
  if (weights.values.cols() != shapes || weights.values.rows() != frames)
    throw FileError(path, "",
                    "cannot write: " + std::to_string(weights.values.rows()) + "x" +
                        std::to_string(weights.values.cols()) + " values for " +
                        std::to_string(frames) + " frames and " + std::to_string(shapes) +
                        " shapes");
  if (shapes == 0) throw FileError(path, "", "cannot write: no shapes");
  std::unordered_map<std::string_view, bool> seen;
  for (const std::string& name : weights.shapeNames) {
    if (name.empty() || name != trimmed(name) || name.find_first_of(",\n\"") != std::string::npos)
      throw FileError(path, "",
                      "cannot write shape name '" + name +
                          "': empty, padded or containing a comma, quote or newline");
    if (!seen.emplace(name, true).second)
      throw FileError(path, "", "cannot write: duplicate shape name '" + name + "'");
  }
  for (std::size_t i = 0; i < weights.frames.size(); ++i)
    if (weights.frames[i] < 0 || (i > 0 && weights.frames[i] <= weights.frames[i - 1]))
      throw FileError(path, "",
                      "cannot write: frame " + std::to_string(weights.frames[i]) + " at row " +
                          std::to_string(i) +
                          " (frames must be non-negative and increase strictly)");
  if (!weights.values.allFinite())
    throw FileError(path, "", "cannot write: a weight is not finite");

  std::string out = "frame";
  for (const std::string& name : weights.shapeNames) out += "," + name;
  out += '\n';
  out.reserve(out.size() + static_cast<std::size_t>(frames) * (8 + 9 * shapes));
  const auto append = [&out](auto number) {
    char buffer[32];  // the shortest round-trip form of any double fits in 24
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, number);
    out.append(buffer, result.ptr);
  };
  for (Eigen::Index r = 0; r < frames; ++r) {
    append(weights.frames[static_cast<std::size_t>(r)]);
    for (Eigen::Index c = 0; c < shapes; ++c) {
      out += ',';
      append(weights.values(r, c));
    }
    out += '\n';
  }
  writeFileAtomically(path, out);
}

}  // namespace markerlab
