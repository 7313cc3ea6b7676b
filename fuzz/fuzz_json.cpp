// libFuzzer target: the layout and study JSON readers, on the same bytes. A study's paths are
// relative to the temporary file, so the files they name almost never exist: the study
// reader's own checks are what is exercised.
#include "fuzz_reader.h"
#include "io/layout_io.h"
#include "io/study_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  markerlab::fuzz::readFromBytes(data, size, ".layout.json", [](const std::filesystem::path& p) {
    markerlab::readLayout(p);
  });
  return markerlab::fuzz::readFromBytes(data, size, ".study.json",
                                        [](const std::filesystem::path& p) { markerlab::readStudy(p); });
}
