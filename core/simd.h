#pragma once
// Which vector unit the hot kernels use: SSE2 (every x86-64) or AVX2, chosen at run time.
// Both paths do the same IEEE operations in the same order per lane (AVX2 only has more
// lanes, and no FMA is used anywhere), so the results are bit for bit the same on either:
// the choice is a matter of speed only.
#include <string>

namespace markerlab {

enum class SimdPath { Sse2, Avx2 };

// Whether this CPU and operating system run AVX2 code.
bool avx2Supported();

// The path the kernels take: AVX2 where it is supported, else SSE2. The environment variable
// MARKERLAB_SIMD=sse2 forces SSE2; MARKERLAB_SIMD=avx2 asks for AVX2 (SSE2 where the CPU does
// not have it). Read once, at the first call.
SimdPath simdPath();

// Forces a path (tests, benchmarks) and returns the previous one. Asking for AVX2 on a CPU
// without it throws InputError. Not meant to be changed while kernels run on other threads.
SimdPath setSimdPath(SimdPath path);

std::string toString(SimdPath path);

// Forces a path for the lifetime of the object, then restores the previous one (tests,
// benchmarks).
class ScopedSimdPath {
 public:
  explicit ScopedSimdPath(SimdPath path) : previous_(setSimdPath(path)) {}
  ~ScopedSimdPath() { setSimdPath(previous_); }
  ScopedSimdPath(const ScopedSimdPath&) = delete;
  ScopedSimdPath& operator=(const ScopedSimdPath&) = delete;

 private:
  SimdPath previous_;
};

}  // namespace markerlab
