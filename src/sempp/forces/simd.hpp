#pragma once
// Portable SIMD over doubles with GCC vector extensions; exp inlined from xsimd (within 1 ulp of
// libm, tests/unit/test_engine.cpp), about 5 % faster steps than a call to glibc's libmvec.
// Lanes are filled by transposed vector loads (load_transposed): on the development machine (AMD
// EPYC, AVX-512) the hardware gather instructions made the kernel about 25 % slower.
// The width is fixed at compile time, so results do not depend on the thread count.
#include <cstdint>

#include "sempp/core/xsimd.hpp"

namespace sempp::simd {

#if defined(__AVX512F__)
inline constexpr int kLanes = 8;
#elif defined(__AVX2__)
inline constexpr int kLanes = 4;
#else
inline constexpr int kLanes = 2;
#endif

using vd = double __attribute__((vector_size(kLanes * 8)));
using vi = std::int64_t __attribute__((vector_size(kLanes * 8)));

// exp without a call: the kernel's vectors stay in registers.
#if defined(__AVX512F__)
using Arch = xsimd::avx512f;
#elif defined(__AVX2__)
using Arch = xsimd::avx2;
#else
using Arch = xsimd::sse2;
#endif
// xsimd converts round(x / ln 2) to an integer before it selects 0 or inf outside [-745.2, 709.8],
// which is undefined behaviour for x = -inf, +inf, NaN or |x| > 6e18 (found by fuzz_checkpoint: a
// state with elements ~1e300 apart). Arguments are clamped to [-746, 710] first (exp is 0 and inf
// there already) and NaN lanes are returned as NaN.
inline vd exp(vd x) {
  using Batch = xsimd::batch<double, Arch>;
  using Register = typename Batch::register_type;
  const vd lo = vd{} - 746.0, hi = vd{} + 710.0;
  vd clamped = x > lo ? x : lo;  // NaN -> lo
  clamped = clamped < hi ? clamped : hi;
  const vd e = (vd)(Register)xsimd::exp(Batch((Register)clamped));
  return x == x ? e : x;
}

inline vd broadcast(double x) { return vd{} + x; }

// Transposed load of kLanes records of four doubles: a[l], b[l], c[l], d[l] = rec[l][0..3]. Four
// vector loads and shuffles per record pair instead of one scalar load per lane and component.
inline void load_transposed(const double* const* rec, vd& a, vd& b, vd& c, vd& d) {
  using v4 = double __attribute__((vector_size(32)));
  auto load = [&](int l) {
    v4 r;
    __builtin_memcpy(&r, rec[l], sizeof r);
    return r;
  };
#if defined(__AVX512F__)
  const vd a0 = __builtin_shufflevector(load(0), load(4), 0, 1, 2, 3, 4, 5, 6, 7);
  const vd a1 = __builtin_shufflevector(load(1), load(5), 0, 1, 2, 3, 4, 5, 6, 7);
  const vd a2 = __builtin_shufflevector(load(2), load(6), 0, 1, 2, 3, 4, 5, 6, 7);
  const vd a3 = __builtin_shufflevector(load(3), load(7), 0, 1, 2, 3, 4, 5, 6, 7);
  const vd t0 = __builtin_shufflevector(a0, a1, 0, 8, 2, 10, 4, 12, 6, 14);  // r0.0 r1.0 r0.2 r1.2 | r4.. r5..
  const vd t1 = __builtin_shufflevector(a0, a1, 1, 9, 3, 11, 5, 13, 7, 15);
  const vd t2 = __builtin_shufflevector(a2, a3, 0, 8, 2, 10, 4, 12, 6, 14);
  const vd t3 = __builtin_shufflevector(a2, a3, 1, 9, 3, 11, 5, 13, 7, 15);
  a = __builtin_shufflevector(t0, t2, 0, 1, 8, 9, 4, 5, 12, 13);
  c = __builtin_shufflevector(t0, t2, 2, 3, 10, 11, 6, 7, 14, 15);
  b = __builtin_shufflevector(t1, t3, 0, 1, 8, 9, 4, 5, 12, 13);
  d = __builtin_shufflevector(t1, t3, 2, 3, 10, 11, 6, 7, 14, 15);
#elif defined(__AVX2__)
  const vd r0 = load(0), r1 = load(1), r2 = load(2), r3 = load(3);
  const vd t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6), t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
  const vd t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6), t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
  a = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  c = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  b = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  d = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
#else
  for (int l = 0; l < kLanes; ++l) a[l] = rec[l][0], b[l] = rec[l][1], c[l] = rec[l][2], d[l] = rec[l][3];
#endif
}

// Round to nearest (ties to even) for |x| < 2^51, without a library call.
inline vd round_nearest(vd x) {
  const vd magic = broadcast(6755399441055744.0);  // 1.5 * 2^52
  return (x + magic) - magic;
}

inline vd select(vi mask, vd a, vd b) { return mask ? a : b; }
inline vd max(vd a, vd b) { return a > b ? a : b; }

inline double sum(vd v) {
  double s = 0.0;
  for (int l = 0; l < kLanes; ++l) s += v[l];
  return s;
}

}  // namespace sempp::simd
