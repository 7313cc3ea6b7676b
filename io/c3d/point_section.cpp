#include "io/c3d/point_section.h"

#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>

#include "io/file_error.h"
#include "io/text_util.h"

namespace markerlab::c3d {

namespace fs = std::filesystem;

namespace {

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

// The file being read, for the steps below.
struct Source {
  const fs::path& path;
  const Header& header;
  const ParameterValues& values;
  std::string note;  // why the parameter list ended early, for messages about a missing one
};

// The two counts must agree: the frame layout depends on it and there is no way to tell which
// one is wrong.
int pointCount(const Source& src) {
  const int headerPoints = src.header.word(2);
  int points = headerPoints;
  if (const auto used = src.values.number("POINT", "USED")) {
    points = clampToInt(*used);
    if (points != headerPoints || *used != std::floor(*used))
      throw FileError(src.path, src.values.place("POINT", "USED", "header word 2"),
                      "POINT:USED is " + numberText(*used) + " but the header says " +
                          std::to_string(headerPoints) +
                          " (header word 2); expected them to agree, since they fix the size "
                          "of a frame");
  }
  if (points <= 0)
    throw FileError(src.path, src.values.place("POINT", "USED", "header word 2"),
                    "the file has no 3D points (POINT:USED and header word 2 are 0; expected "
                    "at least one marker)");
  return points;
}

void readScale(const Source& src, PointSection& out) {
  double scale = src.header.real(7);
  if (const auto s = src.values.number("POINT", "SCALE"); s && *s != 0.0 && std::isfinite(*s))
    scale = *s;
  if (scale == 0.0 || !std::isfinite(scale))
    throw FileError(src.path, src.values.place("POINT", "SCALE", "header words 7-8"),
                    "POINT:SCALE and header words 7-8 are " + std::to_string(scale) +
                        " (expected a non-zero scale, negative for float storage)");
  out.scale = scale;
  out.floatStorage = scale < 0.0;
}

// Lengths: the take is in mm. A missing or blank POINT:UNITS is mm (formats.md: lengths are
// mm unless a file says otherwise, and the C3D writers that leave it out mean mm); any unit
// but mm, cm or m is refused, since a guessed scale would make a silently wrong analysis.
void readUnits(const Source& src, PointSection& out) {
  const auto unitTexts = src.values.strings("POINT", "UNITS");
  if (unitTexts && !unitTexts->empty()) out.units = trimBoth(unitTexts->front());
  if (const Parameter* p = src.values.parameters().find("POINT", "UNITS"); p && !unitTexts)
    throw FileError(src.path, src.values.place("POINT", "UNITS", ""),
                    "POINT:UNITS is not text (type " + std::to_string(p->type) +
                        "; expected a character parameter: mm, cm or m)");
  if (const std::string unit = text_util::upper(out.units); unit == "M")
    out.unitFactor = 1000.0;
  else if (unit == "CM")
    out.unitFactor = 10.0;
  else if (!unit.empty() && unit != "MM")
    throw FileError(src.path, src.values.place("POINT", "UNITS", ""),
                    "POINT:UNITS is '" + text_util::printable(out.units) +
                        "' (expected mm, cm or m, in any case; a missing or blank POINT:UNITS is "
                        "taken as mm)");
}

// The frame count the file claims, and which field it came from.
struct FrameClaim {
  double frames = 0.0;
  std::string from;
};

// POINT:FRAMES is int16 and wraps past 32767 (read unsigned); longer takes keep the true count
// in POINT:LONG_FRAMES or TRIAL.
FrameClaim claimedFrames(const Source& src, PointSection& out) {
  FrameClaim claim{std::round(src.values.number("POINT", "FRAMES").value_or(0.0)), "POINT:FRAMES"};
  const int headerFirst = src.header.word(4);
  const int headerLast = src.header.word(5);
  if (claim.frames == 0.0 && headerLast >= headerFirst) {
    claim.frames = headerLast - headerFirst + 1;
    claim.from = "header words 4-5";
  }
  if (const auto longFrames = src.values.number("POINT", "LONG_FRAMES");
      longFrames && std::isfinite(*longFrames) && *longFrames > claim.frames) {
    claim.frames = std::round(*longFrames);
    claim.from = "POINT:LONG_FRAMES";
  }
  out.firstFrame = headerFirst;
  out.lastFrame = headerLast;
  const auto trialStart = src.values.longNumber("TRIAL", "ACTUAL_START_FIELD");
  const auto trialEnd = src.values.longNumber("TRIAL", "ACTUAL_END_FIELD");
  if (trialStart && trialEnd && *trialEnd >= *trialStart) {
    if (*trialEnd - *trialStart + 1 > claim.frames) {
      claim.frames = *trialEnd - *trialStart + 1;
      claim.from = "TRIAL:ACTUAL_START_FIELD..ACTUAL_END_FIELD";
    }
    if (*trialEnd > 65535.0) {
      out.firstFrame = clampToInt(*trialStart);
      out.lastFrame = clampToInt(*trialEnd);
    }
  }
  if (!(claim.frames >= 1.0))  // also NaN
    throw FileError(src.path, src.values.place("POINT", "FRAMES", "header words 4-5"),
                    "the file has no frames (POINT:FRAMES is 0 and the header's frames are " +
                        std::to_string(headerFirst) + ".." + std::to_string(headerLast) + ")");
  return claim;
}

void readDataStart(const Source& src, PointSection& out) {
  int dataStart = src.header.word(9);
  if (const auto d = src.values.number("POINT", "DATA_START"); d && *d > 0.0)
    dataStart = clampToInt(*d);
  if (dataStart < 2)
    throw FileError(src.path, src.values.place("POINT", "DATA_START", "header word 9"),
                    "the point data is said to start at block " + std::to_string(dataStart) +
                        " (POINT:DATA_START, else header word 9; expected 2 or later)" + src.note);
  out.dataStartBlock = dataStart;
  out.dataOffset = static_cast<std::size_t>(dataStart - 1) * kBlock;
  if (out.dataOffset >= src.header.file->size())
    throw FileError(src.path, src.values.place("POINT", "DATA_START", "header word 9"),
                    "the point data is said to start at block " + std::to_string(dataStart) +
                        ", past the end of the file (" + std::to_string(src.header.blocks()) +
                        " blocks)");
}

// Checks the size before anything is allocated: a corrupt count must not become a huge
// allocation.
void checkFramesFit(const Source& src, const FrameClaim& claim, PointSection& out) {
  out.analogSamplesPerFrame = src.header.word(3);
  const std::size_t valueBytes = out.floatStorage ? 4 : 2;
  out.frameBytes = (4 * static_cast<std::size_t>(out.points) +
                    static_cast<std::size_t>(out.analogSamplesPerFrame)) *
                   valueBytes;
  const std::size_t available = src.header.file->size() - out.dataOffset;
  const std::size_t completeFrames = available / out.frameBytes;
  if (claim.frames > static_cast<double>(completeFrames)) {
    const double needed = claim.frames * static_cast<double>(out.frameBytes);
    throw FileError(
        src.path, "frame " + std::to_string(completeFrames),
        "the file ends in frame " + std::to_string(completeFrames) +
            " (0-based): " + numberText(claim.frames) + " frames (" + claim.from + ") of " +
            std::to_string(out.frameBytes) + " bytes (" + std::to_string(out.points) + " points, " +
            std::to_string(out.analogSamplesPerFrame) + " analog samples) need " +
            numberText(needed) + " bytes from block " + std::to_string(out.dataStartBlock) +
            ", but the file has only " + std::to_string(available) +
            " bytes from there, room for " + std::to_string(completeFrames) +
            " frames (expected the whole take: truncated, or a wrong frame count?)");
  }
  out.frames = static_cast<int>(claim.frames);
}

double frameRate(const Source& src) {
  double rate = src.header.real(11);
  if (const auto r = src.values.number("POINT", "RATE"); r && std::isfinite(*r) && *r > 0.0)
    rate = *r;
  if (!std::isfinite(rate) || rate <= 0.0)
    throw FileError(src.path, src.values.place("POINT", "RATE", "header words 11-12"),
                    "the frame rate is " + std::to_string(rate) +
                        " (POINT:RATE, else header words 11-12; expected a positive rate)" +
                        src.note);
  return rate;
}

void readLabels(const Source& src, PointSection& out) {
  std::vector<std::string> labels;
  if (auto first = src.values.strings("POINT", "LABELS")) labels = std::move(*first);
  for (int k = 2;; ++k) {
    const auto more = src.values.strings("POINT", "LABELS" + std::to_string(k));
    if (!more) break;
    labels.insert(labels.end(), more->begin(), more->end());
  }
  out.labelCount = static_cast<int>(labels.size());
  const std::string labelPlace = src.values.place("POINT", "LABELS", "POINT:LABELS");
  if (!src.values.strings("POINT", "LABELS"))
    throw FileError(src.path, "POINT:LABELS",
                    "the file has no POINT:LABELS (expected a label for each of the " +
                        std::to_string(out.points) + " points)" + src.note);
  if (out.labelCount < out.points)
    throw FileError(src.path, labelPlace,
                    "POINT:LABELS has " + std::to_string(out.labelCount) +
                        " labels but POINT:USED is " + std::to_string(out.points) +
                        " (expected a label for every point)" + src.note);
  labels.resize(static_cast<std::size_t>(out.points));
  std::unordered_map<std::string, int> seen;
  for (int m = 0; m < out.points; ++m) {
    const std::string& label = labels[static_cast<std::size_t>(m)];
    if (label.empty())
      throw FileError(src.path, labelPlace,
                      "point " + std::to_string(m) + " has an empty label (expected a name)");
    if (const auto [it, fresh] = seen.emplace(label, m); !fresh)
      throw FileError(src.path, labelPlace,
                      "label '" + label + "' names both point " + std::to_string(it->second) +
                          " and point " + std::to_string(m) + " (expected unique labels)");
  }
  out.labels = std::move(labels);
}

}  // namespace

PointSection readPointSection(const fs::path& path, const Header& header,
                              const ParameterValues& values) {
  const Source src{path, header, values, values.parameters().noteForMissing()};
  PointSection out;
  out.points = pointCount(src);
  readScale(src, out);
  readUnits(src, out);
  const FrameClaim claim = claimedFrames(src, out);
  readDataStart(src, out);
  checkFramesFit(src, claim, out);
  out.rateHz = frameRate(src);
  readLabels(src, out);
  return out;
}

}  // namespace markerlab::c3d
