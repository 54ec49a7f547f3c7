#pragma once
// Portable SIMD over doubles with GCC vector extensions; exp inlined from xsimd (within 1 ulp of
// libm, tests/unit/test_engine.cpp), about 5 % faster steps than a call to glibc's libmvec.
// Lanes are filled by scalar loads: on the development machine (AMD EPYC, AVX-512) the hardware
// gather instructions made the kernel about 25 % slower.
// The width is fixed at compile time, so results do not depend on the thread count.
#include <cstdint>

#include <xsimd/xsimd.hpp>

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
inline vd exp(vd x) {
  using Batch = xsimd::batch<double, Arch>;
  using Register = typename Batch::register_type;
  return (vd)(Register)xsimd::exp(Batch((Register)x));
}

inline vd broadcast(double x) { return vd{} + x; }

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
