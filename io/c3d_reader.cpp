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

Take readC3d(const fs::path& path, C3dInfo* info, Eigen::MatrixXf* residualWords) {
  const c3d::Bytes file = c3d::readWholeFile(path);
  const c3d::Header header = c3d::readHeader(path, file);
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
  const long nonFinite = c3d::decodePoints(header.decoder.processor, section.floatStorage,
                                           file.data() + section.dataOffset, section.frameBytes,
                                           static_cast<float>(std::abs(section.scale)),
                                           section.unitFactor, take, residualWords);
  if (info) fillInfo(header, section, nonFinite, *info);
  return take;
}

}  // namespace markerlab
