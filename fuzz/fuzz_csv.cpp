// libFuzzer target: the CSV take reader.
#include "fuzz_reader.h"
#include "io/csv_take.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return markerlab::fuzz::readFromBytes(data, size, ".csv", [](const std::filesystem::path& p) {
    markerlab::readCsvTake(p);
  });
}
