// libFuzzer target: the TRC reader.
#include "fuzz_reader.h"
#include "io/trc_take.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return markerlab::fuzz::readFromBytes(data, size, ".trc", [](const std::filesystem::path& p) {
    markerlab::readTrcTake(p);
  });
}
