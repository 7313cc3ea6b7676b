#include "simd.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "error.h"

namespace markerlab {

namespace {

SimdPath initialPath() {
  const bool avx2 = avx2Supported();
  const char* asked = std::getenv("MARKERLAB_SIMD");
  if (asked && std::strcmp(asked, "sse2") == 0) return SimdPath::Sse2;
  return avx2 ? SimdPath::Avx2 : SimdPath::Sse2;
}

std::atomic<SimdPath>& currentPath() {
  static std::atomic<SimdPath> path{initialPath()};
  return path;
}

}  // namespace

bool avx2Supported() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  // GCC's and Clang's check includes the operating system's support of the YMM state.
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported;
#else
  return false;
#endif
}

SimdPath simdPath() {
  return currentPath().load(std::memory_order_relaxed);
}

SimdPath setSimdPath(SimdPath path) {
  if (path == SimdPath::Avx2 && !avx2Supported())
    throw InputError("this CPU does not support AVX2");
  return currentPath().exchange(path, std::memory_order_relaxed);
}

std::string toString(SimdPath path) {
  return path == SimdPath::Avx2 ? "avx2" : "sse2";
}

}  // namespace markerlab
