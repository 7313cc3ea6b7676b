#include "c3d_reader.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "io/c3d/bytes.h"
#include "io/c3d/header.h"
#include "io/c3d/parameters.h"
#include "io/c3d/point_section.h"
#include "io/c3d/points.h"

namespace markerlab {

namespace fs = std::filesystem;

namespace {

// Records may overrun the section size in byte 3 but cannot reach into the point data, so the
// data start (when it lies after the parameters) bounds the walk; else the file end.
std::size_t parameterBound(const c3d::Header& header) {
  const c3d::Bytes& file = *header.file;
  std::size_t bound = file.size();
  if (const int headerData = header.word(9); headerData > header.parameterBlock) {
    const std::size_t declaredEnd =
        header.parameterStart + file[header.parameterStart + 2] * c3d::kBlock;
    const std::size_t dataAt = static_cast<std::size_t>(headerData - 1) * c3d::kBlock;
    bound = std::min(file.size(), std::max(declaredEnd, dataAt));
  }
  return bound;
}

const char* processorName(c3d::Processor p) {
  switch (p) {
    case c3d::Processor::Dec:
      return "DEC";
    case c3d::Processor::Mips:
      return "MIPS";
    case c3d::Processor::Intel:
      break;
  }
  return "Intel";
}

void fillInfo(const c3d::Header& header, const c3d::PointSection& section, long nonFinite,
              C3dInfo& info) {
  info.processor = processorName(header.decoder.processor);
  info.floatStorage = section.floatStorage;
  info.pointScale = section.scale;
  info.pointsUsed = section.points;
  info.labelCount = section.labelCount;
  info.frames = section.frames;
  info.firstFrame = section.firstFrame;
  info.lastFrame = section.lastFrame;
  info.rateHz = section.rateHz;
  info.analogSamplesPerFrame = section.analogSamplesPerFrame;
  info.parameterBlock = header.parameterBlock;
  info.dataStartBlock = section.dataStartBlock;
  info.units = section.units;
  info.nonFiniteSamples = nonFinite;
  info.warnings = section.warnings;
}

}  // namespace

// Point data past the file's start is read this many bytes of frames at a time.
constexpr std::size_t kChunkBytes = std::size_t{16} << 20;

Take readC3d(const fs::path& path, C3dInfo* info, Eigen::MatrixXf* residualWords) {
  c3d::FileReader reader(path);
  c3d::Bytes file;
  reader.read(0, std::min(reader.size(), c3d::kStartBytes), file, "header");
  const c3d::Header header = c3d::readHeader(path, file, reader.size());
  const c3d::Parameters params = c3d::parseParameters(
      path, file, header.decoder, header.parameterStart, parameterBound(header));
  const c3d::ParameterValues values(file, header.decoder, params);
  c3d::PointSection section = c3d::readPointSection(path, header, values);

  Take take;
  take.source = path.string();
  take.rateHz = section.rateHz;
  take.markerNames = std::move(section.labels);
  take.positionsMm.resize(section.frames, 3 * section.points);
  if (residualWords) residualWords->resize(section.frames, section.points);
  const auto scale = static_cast<float>(std::abs(section.scale));
  const auto decode = [&](const unsigned char* data, Eigen::Index first, Eigen::Index frames) {
    return c3d::decodePoints(header.decoder.processor, section.floatStorage, data,
                             section.frameBytes, first, frames, scale, section.unitFactor, take,
                             residualWords);
  };
  // The section's size was checked against the file's: the frames are all in the file.
  long nonFinite = 0;
  const Eigen::Index frames = section.frames;
  if (section.dataOffset + static_cast<std::size_t>(frames) * section.frameBytes <= file.size()) {
    nonFinite = decode(file.data() + section.dataOffset, 0, frames);
  } else {
    const auto chunkFrames =
        static_cast<Eigen::Index>(std::max<std::size_t>(1, kChunkBytes / section.frameBytes));
    c3d::Bytes chunk;
    for (Eigen::Index first = 0; first < frames; first += chunkFrames) {
      const Eigen::Index n = std::min(chunkFrames, frames - first);
      reader.read(section.dataOffset + static_cast<std::size_t>(first) * section.frameBytes,
                  static_cast<std::size_t>(n) * section.frameBytes, chunk,
                  "frame " + std::to_string(first));
      nonFinite += decode(chunk.data(), first, n);
    }
  }
  if (info) fillInfo(header, section, nonFinite, *info);
  return take;
}

}  // namespace markerlab
