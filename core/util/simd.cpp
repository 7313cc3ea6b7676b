#include "core/util/simd.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "core/util/error.h"

namespace markerlab {

namespace {

SimdPath initialPath() {
  SimdPath widest = SimdPath::Sse2;
  if (avx2Supported()) widest = SimdPath::Avx2;
  if (avx512Supported()) widest = SimdPath::Avx512;
  const char* asked = std::getenv("MARKERLAB_SIMD");
  if (asked && std::strcmp(asked, "sse2") == 0) return SimdPath::Sse2;
  if (asked && std::strcmp(asked, "avx2") == 0 && widest > SimdPath::Avx2) return SimdPath::Avx2;
  return widest;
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

bool avx512Supported() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  // As for AVX2, the check includes the operating system's support of the ZMM state.
  static const bool supported =
      avx2Supported() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return supported;
#else
  return false;
#endif
}

bool simdSupported(SimdPath path) {
  switch (path) {
    case SimdPath::Sse2:
      return true;
    case SimdPath::Avx2:
      return avx2Supported();
    case SimdPath::Avx512:
      return avx512Supported();
  }
  return false;
}

std::vector<SimdPath> supportedSimdPaths() {
  std::vector<SimdPath> paths;
  for (SimdPath path : {SimdPath::Sse2, SimdPath::Avx2, SimdPath::Avx512})
    if (simdSupported(path)) paths.push_back(path);
  return paths;
}

SimdPath simdPath() {
  return currentPath().load(std::memory_order_relaxed);
}

SimdPath setSimdPath(SimdPath path) {
  if (!simdSupported(path)) throw InputError("this CPU does not support " + toString(path));
  return currentPath().exchange(path, std::memory_order_relaxed);
}

std::string toString(SimdPath path) {
  switch (path) {
    case SimdPath::Sse2:
      return "sse2";
    case SimdPath::Avx2:
      return "avx2";
    case SimdPath::Avx512:
      return "avx512";
  }
  return "sse2";
}

}  // namespace markerlab
