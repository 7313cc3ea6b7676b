#pragma once
// Which vector unit the hot kernels use: SSE2 (every x86-64), AVX2 or AVX-512, chosen at run
// time. Every path does the same IEEE operations in the same order per lane (the wider ones
// only have more lanes, and no FMA is used anywhere), so the results are bit for bit the same
// on any of them: the choice is a matter of speed only. (One kernel computes something else
// and proves it the same: k-means takes a point's nearest centroid from float
// distances only where an error bound shows the double distances pick the same one.)
#include <string>
#include <vector>

namespace markerlab {

// Ordered by width: a path implies the ones before it.
enum class SimdPath { Sse2, Avx2, Avx512 };

// Whether this CPU and operating system run AVX2 code; AVX-512 code (F and DQ, with the
// ZMM state saved by the operating system).
bool avx2Supported();
bool avx512Supported();
bool simdSupported(SimdPath path);
// Every path this CPU runs, narrowest first (tests compare them all).
std::vector<SimdPath> supportedSimdPaths();

// The path the kernels take: the widest the CPU supports. The environment variable
// MARKERLAB_SIMD=sse2 or =avx2 caps it at that width (MARKERLAB_SIMD=avx512 is the default
// where the CPU has it). Read once, at the first call.
SimdPath simdPath();

// Forces a path (tests, benchmarks) and returns the previous one. Asking for a path the CPU
// does not have throws InputError. Not meant to be changed while kernels run on other threads.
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
