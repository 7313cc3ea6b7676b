#include "io/c3d/header.h"

#include <string>

#include "io/c3d/parameters.h"
#include "io/file_error.h"

namespace markerlab::c3d {

namespace fs = std::filesystem;

namespace {

Processor processorOf(const fs::path& path, const Bytes& file, std::size_t at) {
  switch (file[at]) {
    case 84:
      return Processor::Intel;
    case 85:
      return Processor::Dec;
    case 86:
      return Processor::Mips;
    default:
      throw FileError(path, placeOf(at),
                      "the processor type is " + std::to_string(file[at]) +
                          " (expected 84 Intel, 85 DEC or 86 MIPS)");
  }
}

}  // namespace

Header readHeader(const fs::path& path, const Bytes& file, std::size_t fileSize) {
  const std::size_t size = fileSize;
  if (size == 0) throw FileError(path, "", "the file is empty (expected a C3D file)");
  if (size < kBlock)
    throw FileError(path, "header",
                    "the file is " + std::to_string(size) +
                        " bytes, shorter than the 512-byte C3D header (truncated?)");
  if (file[1] != 0x50)
    throw FileError(path, "header byte 2",
                    "the key is " + std::to_string(file[1]) +
                        " (expected 80 = 0x50, as in every C3D file): not a C3D file");
  Header header;
  header.file = &file;
  header.fileSize = fileSize;
  header.parameterBlock = file[0];
  if (header.parameterBlock < 2)
    throw FileError(path, "header byte 1",
                    "the parameter section is said to start at block " +
                        std::to_string(header.parameterBlock) + " (expected 2 or later)");
  header.parameterStart = static_cast<std::size_t>(header.parameterBlock - 1) * kBlock;
  if (header.parameterStart + 4 > size)
    throw FileError(path, "header byte 1",
                    "the parameter section is said to start at block " +
                        std::to_string(header.parameterBlock) + ", past the end of the file (" +
                        std::to_string(header.blocks()) + " blocks)");
  // The header is in the processor's byte order too.
  header.decoder.processor = processorOf(path, file, header.parameterStart + 3);
  return header;
}

}  // namespace markerlab::c3d
