// libFuzzer target: the scan reader. The first byte picks the format (0 .obj, MarkerLab's own
// parser; 1 .ply, 2 .off, 3 .stl, OpenMesh's readers behind readScan's checks), the rest is
// the file.
#include "fuzz_reader.h"
#include "io/scan_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* file = data + 1;
  const std::size_t bytes = size - 1;
  // One call per extension: each keeps its own temporary file name (fuzz_reader.h).
  auto read = [](const std::filesystem::path& p) { markerlab::readScan(p); };
  switch (data[0] % 4) {
    case 0:
      return markerlab::fuzz::readFromBytes(file, bytes, ".obj", [&](const auto& p) { read(p); });
    case 1:
      return markerlab::fuzz::readFromBytes(file, bytes, ".ply", [&](const auto& p) { read(p); });
    case 2:
      return markerlab::fuzz::readFromBytes(file, bytes, ".off", [&](const auto& p) { read(p); });
    default:
      return markerlab::fuzz::readFromBytes(file, bytes, ".stl", [&](const auto& p) { read(p); });
  }
}
