// libFuzzer target: the C3D reader, and for every file it reads, the writer's round trip:
// what readC3d gives must write and read back as the same labels and float-rounded samples.
#include <cmath>
#include <cstdlib>
#include <limits>

#include "fuzz_reader.h"
#include "io/c3d_reader.h"
#include "io/c3d_writer.h"

namespace {

void roundTrip(const markerlab::Take& take) {
  static const std::filesystem::path copy =
      std::filesystem::temp_directory_path() /
      ("markerlab_fuzz_copy_" + std::to_string(::getpid()) + ".c3d");
  markerlab::Take back;
  try {  // a take readC3d gave must be writable and readable: an error here is a bug
    markerlab::writeC3d(copy, take);
    back = markerlab::readC3d(copy);
    std::filesystem::remove(copy);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "round trip failed: %s\n", e.what());
    std::abort();
  }
  if (back.markerNames != take.markerNames || back.frameCount() != take.frameCount() ||
      back.rateHz != static_cast<double>(static_cast<float>(take.rateHz)))
    std::abort();
  for (Eigen::Index f = 0; f < take.positionsMm.rows(); ++f)
    for (Eigen::Index c = 0; c < take.positionsMm.cols(); c += 3) {
      // A sample with a coordinate past float range is written as a gap, as a whole.
      bool finite = true;
      for (int a = 0; a < 3; ++a) finite = finite && std::isfinite(static_cast<float>(take.positionsMm(f, c + a)));
      for (int a = 0; a < 3; ++a) {
        const double got = back.positionsMm(f, c + a);
        const double want = finite ? static_cast<float>(take.positionsMm(f, c + a))
                                   : std::numeric_limits<double>::quiet_NaN();
        if (std::isnan(want) ? !std::isnan(got) : got != want) std::abort();
      }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return markerlab::fuzz::readFromBytes(data, size, ".c3d", [](const std::filesystem::path& p) {
    const markerlab::Take take = markerlab::readC3d(p);
    if (take.markerCount() <= 0 || take.frameCount() <= 0) std::abort();  // promised by readC3d
    roundTrip(take);
  });
}
