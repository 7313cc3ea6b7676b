#pragma once
// Internal to core: one entry point per SIMD path for a kernel written once. A kernel is a
// struct with a member template `run<L>` on the lane count (2 for SSE2, 4 for AVX2, 8 for
// AVX-512; simd_lanes.h), marked [[gnu::always_inline]], and a `Signature` (its function
// type). SimdEntryPoints instantiates it in three functions, each carrying its path's target
// attribute, and dispatchSimd calls the one of the path chosen at run time (simd.h).
//
// Why one function per path and not one template on the path: a target attribute is not a
// template argument, and a kernel compiled for AVX-512 must be inlined into a function that
// carries that attribute (GCC inlines code without one into it, not the other way round). So
// the three entry points below are the only ones, generated here for every kernel, one line
// each.
#include <utility>

#include "core/util/simd.h"
#include "core/util/simd_lanes.h"

namespace markerlab::simd {

template <class Kernel, class Signature = typename Kernel::Signature>
struct SimdEntryPoints;

template <class Kernel, class R, class... Args>
struct SimdEntryPoints<Kernel, R(Args...)> {
  using Function = R (*)(Args...);
  static R sse2(Args... args) { return Kernel::template run<2>(args...); }
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  MARKERLAB_TARGET_AVX2 static R avx2(Args... args) {
    return Kernel::template run<4>(args...);
  }
  MARKERLAB_TARGET_AVX512 static R avx512(Args... args) {
    return Kernel::template run<8>(args...);
  }
#endif
  // The entry point of `path`, for a kernel called many times in one run (chosen once).
  static Function forPath(SimdPath path) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
    if (path == SimdPath::Avx512) return avx512;
    if (path == SimdPath::Avx2) return avx2;
#else
    (void)path;
#endif
    return sse2;
  }
};

// The kernel on `path`, called directly (no function pointer).
template <class Kernel, class... Args>
[[gnu::always_inline]] inline auto dispatchSimd(SimdPath path, Args&&... args) {
  using Entry = SimdEntryPoints<Kernel>;
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (path == SimdPath::Avx512) return Entry::avx512(std::forward<Args>(args)...);
  if (path == SimdPath::Avx2) return Entry::avx2(std::forward<Args>(args)...);
#else
  (void)path;
#endif
  return Entry::sse2(std::forward<Args>(args)...);
}

}  // namespace markerlab::simd
