// libFuzzer target: the blendshape weight table reader (truth and held-out weights).
#include "fuzz_reader.h"
#include "io/weights_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return markerlab::fuzz::readFromBytes(
      data, size, ".weights.csv",
      [](const std::filesystem::path& p) { markerlab::readWeightsCsv(p); });
}
