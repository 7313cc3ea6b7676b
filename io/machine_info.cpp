#include "machine_info.h"

#include <fstream>
#include <thread>

#include "core/util/parallel.h"
#include "core/util/simd.h"
#include "text_util.h"

namespace markerlab {

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with("model name")) continue;
    const auto colon = line.find(':');
    if (colon != std::string::npos) return std::string(text_util::trim(line.substr(colon + 1)));
  }
  return "unknown CPU";
}

std::string describeMachine(int threads) {
  return "cpu " + cpuModel() + ", simd " + toString(simdPath()) + ", " +
         std::to_string(resolveThreadCount(threads)) + " threads of " +
         std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

}  // namespace markerlab
