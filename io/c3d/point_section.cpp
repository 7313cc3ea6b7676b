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

// What the parameters and the header's frame range each say (the header's claim is 0 when
// its range is empty, or when the parameters count past what its 16-bit words can hold).
struct FrameClaims {
  FrameClaim parameters;
  FrameClaim header;
  std::string headerRange;  // "1..450"
};

// POINT:FRAMES is int16 and wraps past 32767 (read unsigned); longer takes keep the true count
// in POINT:LONG_FRAMES or TRIAL. Without POINT:FRAMES (or with 0 there) the header's range
// stands in for it, as it always has; the two are compared only when both are given.
FrameClaims claimFrames(const Source& src, PointSection& out) {
  FrameClaims claims;
  FrameClaim& claim = claims.parameters;
  claim = {std::round(src.values.number("POINT", "FRAMES").value_or(0.0)), "POINT:FRAMES"};
  const int headerFirst = src.header.word(4);
  const int headerLast = src.header.word(5);
  const bool compare = claim.frames != 0.0 && headerLast >= headerFirst;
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
  if (compare && !(claim.frames > 65535.0)) {
    claims.header = {static_cast<double>(headerLast - headerFirst + 1), "header words 4-5"};
    claims.headerRange = std::to_string(headerFirst) + ".." + std::to_string(headerLast);
  }
  if (!(claim.frames >= 1.0) && claims.header.frames == 0.0)  // also NaN
    throw FileError(src.path, src.values.place("POINT", "FRAMES", "header words 4-5"),
                    "the file has no frames (POINT:FRAMES is 0 and the header's frames are " +
                        std::to_string(headerFirst) + ".." + std::to_string(headerLast) + ")");
  return claims;
}

bool blockInFile(int block, std::size_t size) {
  return block >= 2 && static_cast<std::size_t>(block - 1) * kBlock < size;
}

void setDataStart(int block, PointSection& out) {
  out.dataStartBlock = block;
  out.dataOffset = static_cast<std::size_t>(block - 1) * kBlock;
}

// POINT:DATA_START, else header word 9. A POINT:DATA_START of 0 or outside the file gives way
// to a header word 9 that lies after the parameters (as BTK and ezc3d read such files), with a
// warning; when neither is in the file the take is refused, naming both.
void readDataStart(const Source& src, PointSection& out) {
  const int headerStart = src.header.word(9);
  const std::size_t size = src.header.fileSize;
  const std::string blocks = std::to_string(src.header.blocks()) + " blocks";
  const auto d = src.values.number("POINT", "DATA_START");
  if (!d) {
    if (headerStart < 2)
      throw FileError(src.path, "header word 9",
                      "the point data is said to start at block " + std::to_string(headerStart) +
                          " (POINT:DATA_START, else header word 9; expected 2 or later)" +
                          src.note);
    if (!blockInFile(headerStart, size))
      throw FileError(src.path, "header word 9",
                      "the point data is said to start at block " + std::to_string(headerStart) +
                          ", past the end of the file (" + blocks + ")");
    return setDataStart(headerStart, out);
  }
  const int parameterStart = *d > 0.0 ? clampToInt(*d) : 0;
  if (*d > 0.0 && blockInFile(parameterStart, size)) return setDataStart(parameterStart, out);
  const std::string place = src.values.place("POINT", "DATA_START", "header word 9");
  const std::string claims = "POINT:DATA_START is " + numberText(*d) + " and header word 9 is " +
                             std::to_string(headerStart);
  if (headerStart > src.header.parameterBlock && blockInFile(headerStart, size)) {
    out.warnings.push_back(src.path.string() + ": " + place + ": " + claims +
                           "; read the point data from block " + std::to_string(headerStart) +
                           " (header word 9), the one that lies in the file (" + blocks + ")");
    return setDataStart(headerStart, out);
  }
  throw FileError(src.path, place,
                  claims +
                      ": the point data start is in neither (expected a block after the "
                      "parameters, at most block " +
                      std::to_string(src.header.blocks()) + ")" + src.note);
}

std::size_t frameBytesOf(const Source& src, PointSection& out) {
  out.analogSamplesPerFrame = src.header.word(3);
  const std::size_t valueBytes = out.floatStorage ? 4 : 2;
  return (4 * static_cast<std::size_t>(out.points) +
          static_cast<std::size_t>(out.analogSamplesPerFrame)) *
         valueBytes;
}

bool fits(double frames, std::size_t completeFrames) {
  return frames >= 1.0 && frames <= static_cast<double>(completeFrames);
}

// Checks the size before anything is allocated: a corrupt count must not become a huge
// allocation. When the parameters and the header's range disagree, the count the file's size
// supports is taken, with a warning naming both: the one that fits; of two that fit, the one
// whose frames end with the file (ezc3d and BTK read the header's count), else the parameter.
void resolveFrames(const Source& src, const FrameClaims& claims, PointSection& out) {
  out.frameBytes = frameBytesOf(src, out);
  const std::size_t available = src.header.fileSize - out.dataOffset;
  const std::size_t completeFrames = available / out.frameBytes;
  const FrameClaim& p = claims.parameters;
  const FrameClaim& h = claims.header;
  const FrameClaim* taken = &p;
  std::string other;
  if (h.frames != 0.0 && h.frames != p.frames) {
    other = p.from + " says " + numberText(p.frames) + " frames but " + h.from + " (frames " +
            claims.headerRange + ") say " + numberText(h.frames);
    // The file's last block is padded: a count "ends with the file" when less than a block is
    // left after its frames.
    const auto endsWithFile = [&](double frames) {
      return fits(frames, completeFrames) &&
             static_cast<double>(available) - frames * static_cast<double>(out.frameBytes) <
                 static_cast<double>(kBlock);
    };
    std::string why = "both fit; the parameter is kept";
    if (!fits(p.frames, completeFrames) && fits(h.frames, completeFrames)) {
      taken = &h;
      why = "the one that fits";
    } else if (!endsWithFile(p.frames) && endsWithFile(h.frames)) {
      taken = &h;
      why = "the one whose frames end with the file";
    } else if (!fits(h.frames, completeFrames)) {
      why = "the one that fits";
    }
    if (fits(taken->frames, completeFrames))
      out.warnings.push_back(
          src.path.string() + ": " + src.values.place("POINT", "FRAMES", "header words 4-5") +
          ": " + other + ", and the file has room for " + std::to_string(completeFrames) +
          " frames from block " + std::to_string(out.dataStartBlock) + "; read " +
          numberText(taken->frames) + " frames (" + taken->from + "), " + why);
  }
  if (!fits(taken->frames, completeFrames)) {
    const double needed = taken->frames * static_cast<double>(out.frameBytes);
    throw FileError(
        src.path, "frame " + std::to_string(completeFrames),
        "the file ends in frame " + std::to_string(completeFrames) +
            " (0-based): " + numberText(taken->frames) + " frames (" + taken->from + ") of " +
            std::to_string(out.frameBytes) + " bytes (" + std::to_string(out.points) + " points, " +
            std::to_string(out.analogSamplesPerFrame) + " analog samples) need " +
            numberText(needed) + " bytes from block " + std::to_string(out.dataStartBlock) +
            ", but the file has only " + std::to_string(available) +
            " bytes from there, room for " + std::to_string(completeFrames) + " frames" +
            (other.empty() ? "" : " (" + other + ": neither fits)") +
            " (expected the whole take: truncated, or a wrong frame count?)");
  }
  out.frames = static_cast<int>(taken->frames);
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
  const FrameClaims claims = claimFrames(src, out);
  readDataStart(src, out);
  resolveFrames(src, claims, out);
  out.rateHz = frameRate(src);
  readLabels(src, out);
  return out;
}

}  // namespace markerlab::c3d
