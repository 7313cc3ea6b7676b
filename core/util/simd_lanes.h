#pragma once
// Internal to core: vector types for the kernels that are compiled three times, with two
// lanes for SSE2, four inside functions marked MARKERLAB_TARGET_AVX2 and eight inside those
// marked MARKERLAB_TARGET_AVX512 (simd.h picks one at run time). Plain IEEE operations per lane, no
// FMA: a lane is rounded exactly as the scalar expression it stands for, whatever the width, so a
// wider path computes the same numbers. Loads and stores go through unaligned, may_alias types
// (MARKERLAB_LOAD/STORE), so that no function takes or returns a vector, whose calling convention
// differs between the paths. (Those types are typedefs: clang drops an alignment below the
// vector's own in an alias-declaration, `using`, and would then load and store as if aligned.)
// The kernels themselves are [[gnu::always_inline]] templates on the
// lane count, inlined into an entry point per path (core/util/simd_dispatch.h).

namespace markerlab::simd {

template <int L>
struct Lanes;
template <>
struct Lanes<2> {
  using Vec = double __attribute__((vector_size(16)));
  using Mask = long long __attribute__((vector_size(16)));
  typedef double Unaligned __attribute__((vector_size(16), aligned(8), may_alias));
};
template <>
struct Lanes<4> {
  using Vec = double __attribute__((vector_size(32)));
  using Mask = long long __attribute__((vector_size(32)));
  typedef double Unaligned __attribute__((vector_size(32), aligned(8), may_alias));
};
template <>
struct Lanes<8> {
  using Vec = double __attribute__((vector_size(64)));
  using Mask = long long __attribute__((vector_size(64)));
  typedef double Unaligned __attribute__((vector_size(64), aligned(8), may_alias));
};

}  // namespace markerlab::simd

// The L lanes at p, as an lvalue (store) or a value (load).
#define MARKERLAB_LOAD(L, p) \
  (*reinterpret_cast<const typename ::markerlab::simd::Lanes<L>::Unaligned*>(p))
#define MARKERLAB_STORE(L, p) \
  (*reinterpret_cast<typename ::markerlab::simd::Lanes<L>::Unaligned*>(p))

#if defined(__x86_64__) && defined(__GNUC__)
#define MARKERLAB_HAVE_AVX2_KERNELS 1
// AVX2 and what it implies, not FMA: a multiply and an add stay two roundings.
#define MARKERLAB_TARGET_AVX2 __attribute__((target("avx2")))
// AVX-512 F and DQ (DQ for the 64-bit integer lanes of the masks), again without FMA. The
// project is compiled with -ffp-contract=off besides, so that no multiply and add are fused.
#define MARKERLAB_TARGET_AVX512 __attribute__((target("avx512f,avx512dq")))
#endif
