#include "take_reader.h"

#include <array>
#include <string>

#include "c3d_reader.h"
#include "csv_take.h"
#include "file_kind.h"
#include "text_util.h"
#include "trc_take.h"

namespace markerlab {

namespace fs = std::filesystem;

namespace {

Take readC3dTake(const fs::path& path, TakeReadInfo& info) {
  C3dInfo c3d;
  Take take = readC3d(path, &c3d);
  info.nonFiniteSamples = c3d.nonFiniteSamples;
  info.warnings.insert(info.warnings.end(), c3d.warnings.begin(), c3d.warnings.end());
  info.c3d = std::move(c3d);
  return take;
}

Take readTrc(const fs::path& path, TakeReadInfo&) {
  return readTrcTake(path);
}
Take readCsv(const fs::path& path, TakeReadInfo&) {
  return readCsvTake(path);
}

bool canReadTrc(const fs::path&, std::string_view first) {
  return looksLikeTrc(first);
}
bool canReadCsv(const fs::path&, std::string_view first) {
  return looksLikeCsvTake(first);
}

const std::array<TakeReader, 3> kReaders{{
    {"C3D", ".c3d", looksLikeC3d, readC3dTake},
    {"TRC", ".trc", canReadTrc, readTrc},
    {"CSV", ".csv", canReadCsv, readCsv},
}};

}  // namespace

std::span<const TakeReader> takeReaders() {
  return kReaders;
}

const TakeReader* takeReaderByContent(const fs::path& path, std::string_view first) {
  for (const TakeReader& reader : kReaders)
    if (reader.canRead(path, first)) return &reader;
  return nullptr;
}

const TakeReader* takeReaderByExtension(const fs::path& path) {
  const std::string extension = text_util::lowerExtension(path);
  for (const TakeReader& reader : kReaders)
    if (reader.extension == extension) return &reader;
  return nullptr;
}

}  // namespace markerlab
