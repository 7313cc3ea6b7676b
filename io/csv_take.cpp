#include "csv_take.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <vector>

#include "atomic_file.h"
#include "file_error.h"
#include "frame_rows.h"
#include "text_util.h"

namespace markerlab {
namespace {

namespace fs = std::filesystem;
using text_util::appendNumber;
using text_util::isNanText;
using text_util::parseDouble;
using text_util::trim;

constexpr std::string_view kRateKey = "rate_hz=";
constexpr const char* kAxes = "XYZ";

std::string place(std::size_t line, std::size_t column) {
  return "line " + std::to_string(line) + " column " + std::to_string(column);
}

}  // namespace

Take readCsvTake(const fs::path& path, double rateHz) {
  // Line numbers from 1, as an editor shows them. Spreadsheets put a UTF-8 byte order mark in
  // front of the header: skipped.
  text_util::LineReader lines(path, "CSV");
  if (lines.fileEmpty())
    throw FileError(path, "", "the file is empty (expected a header 'frame,<name>_X,...')");

  double rate = rateHz;
  std::string_view raw;
  bool found = false;
  while (lines.next(raw)) {
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    if (line.front() != '#') {
      found = true;
      break;
    }
    const std::string_view comment = trim(line.substr(1));
    if (comment.substr(0, kRateKey.size()) != kRateKey) continue;  // other comments: ignored
    const std::string_view value = trim(comment.substr(kRateKey.size()));
    if (!parseDouble(value, rate) || rate <= 0.0)
      throw FileError(
          path, "line " + std::to_string(lines.lineNumber()),
          "expected a positive frame rate after 'rate_hz=', found '" + std::string(value) + "'");
  }
  if (!found)
    throw FileError(path, "", "no header line (expected 'frame,<name>_X,<name>_Y,<name>_Z,...')");

  const std::size_t headerLine = lines.lineNumber();
  // Kept as strings: the reader's next line may reuse the memory of this one.
  std::vector<std::string> header;
  for (std::string_view cell : text_util::splitCells(raw, ',')) header.emplace_back(cell);
  if (trim(header[0]) != "frame")
    throw FileError(
        path, place(headerLine, 1),
        "expected the header to start with 'frame', found '" + std::string(header[0]) + "'");
  if (header.size() == 1)
    throw FileError(path, place(headerLine, 2),
                    "the header has no marker columns (expected <name>_X,<name>_Y,<name>_Z "
                    "after 'frame')");
  if ((header.size() - 1) % 3 != 0)
    throw FileError(path, place(headerLine, header.size()),
                    "the header has " + std::to_string(header.size() - 1) +
                        " columns after 'frame' (expected 3 per marker: <name>_X,<name>_Y,"
                        "<name>_Z)");
  Take take;
  take.source = path.string();
  take.rateHz = rate;
  std::unordered_map<std::string, std::size_t> columnOf;
  for (std::size_t c = 1; c < header.size(); c += 3) {
    const std::string_view first = header[c];
    if (first.size() < 3 || first.substr(first.size() - 2) != "_X")
      throw FileError(path, place(headerLine, c + 1),
                      "expected a column '<name>_X', found '" + std::string(first) + "'");
    const std::string name(first.substr(0, first.size() - 2));
    for (std::size_t a = 1; a < 3; ++a) {
      const std::string expected = name + '_' + kAxes[a];
      if (header[c + a] != expected)
        throw FileError(path, place(headerLine, c + a + 1),
                        "expected '" + expected + "', found '" + std::string(header[c + a]) +
                            "' (each marker has _X, _Y, _Z columns in that order)");
    }
    if (const auto [it, fresh] = columnOf.emplace(name, c + 1); !fresh)
      throw FileError(path, place(headerLine, c + 1),
                      "marker '" + name + "' appears twice (also at column " +
                          std::to_string(it->second) + "; expected unique names)");
    take.markerNames.push_back(name);
  }

  const std::size_t columns = header.size() - 1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FrameRows rows(take.positionsMm, static_cast<Eigen::Index>(columns));
  std::size_t frames = 0;
  while (lines.next(raw)) {
    if (trim(raw).empty()) continue;
    const std::size_t lineNumber = lines.lineNumber();
    const std::vector<std::string_view> cells = text_util::splitCells(raw, ',');
    if (cells.size() != header.size())
      throw FileError(path, place(lineNumber, std::min(cells.size(), header.size()) + 1),
                      "the row has " + std::to_string(cells.size()) + " cells, the header has " +
                          std::to_string(header.size()));
    const std::string_view frameCell = trim(cells[0]);
    double frameValue = 0.0;
    if (!parseDouble(frameCell, frameValue) || frameValue != static_cast<double>(frames))
      throw FileError(path, place(lineNumber, 1),
                      "expected frame index " + std::to_string(frames) + ", found '" +
                          std::string(frameCell) + "' (rows are frames 0, 1, 2, ... in order)");
    double* row = rows.append();
    for (std::size_t c = 1; c < cells.size(); ++c) {
      const std::string_view cell = trim(cells[c]);
      double v = nan;
      if (!cell.empty() && !isNanText(cell) && !parseDouble(cell, v))
        throw FileError(path, place(lineNumber, c + 1),
                        "expected a number, found '" + std::string(cell) + "' (column " +
                            std::string(header[c]) + "; empty or NaN for a missing sample)");
      row[c - 1] = v;
    }
    // A marker is present or absent as a whole: a lone missing coordinate makes a gap.
    for (std::size_t m = 0; m < columns; m += 3) {
      double* xyz = row + m;
      if (std::isnan(xyz[0]) || std::isnan(xyz[1]) || std::isnan(xyz[2]))
        xyz[0] = xyz[1] = xyz[2] = nan;
    }
    ++frames;
  }
  rows.finish();
  return take;
}

void writeCsvTake(const fs::path& path, const Take& take) {
  if (take.positionsMm.cols() != 3 * take.markerCount())
    throw FileError(path, "",
                    "cannot write a take with " + std::to_string(take.markerCount()) +
                        " marker names but " + std::to_string(take.positionsMm.cols()) +
                        " columns (expected 3 per marker)");
  for (const std::string& name : take.markerNames)
    if (name.empty() || name.find_first_of(",\r\n") != std::string::npos)
      throw FileError(path, "",
                      "cannot write marker name '" + name +
                          "' as a CSV column (expected a non-empty name without commas or "
                          "line breaks)");

  std::string out;
  if (std::isfinite(take.rateHz) && take.rateHz > 0.0) {
    out += "# ";
    out += kRateKey;
    appendNumber(out, take.rateHz);
    out += '\n';
  }
  out += "frame";
  for (const std::string& name : take.markerNames)
    for (int a = 0; a < 3; ++a) {
      out += ',';
      out += name;
      out += '_';
      out += kAxes[a];
    }
  out += '\n';
  writeRowsAtomically(path, std::move(out), take.positionsMm.rows(),
                      [&](long long f, std::string& text) {
                        text += std::to_string(f);
                        for (Eigen::Index c = 0; c < take.positionsMm.cols(); ++c) {
                          text += ',';
                          if (const double v = take.positionsMm(f, c); std::isfinite(v))
                            appendNumber(text, v);
                        }
                        text += '\n';
                      });
}

}  // namespace markerlab
