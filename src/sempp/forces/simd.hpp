#pragma once
// Portable SIMD over doubles with GCC vector extensions; exp from glibc's libmvec (the x86-64
// vector function ABI: _ZGVeN8v_exp on AVX-512, _ZGVdN4v_exp on AVX2, _ZGVbN2v_exp otherwise).
// Lanes are filled by scalar loads: on the development machine (AMD EPYC, AVX-512) the hardware
// gather instructions made the kernel about 25 % slower.
// The width is fixed at compile time, so results do not depend on the thread count.
#include <cstdint>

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

}  // namespace sempp::simd

extern "C" {
#if defined(__AVX512F__)
sempp::simd::vd _ZGVeN8v_exp(sempp::simd::vd);
#elif defined(__AVX2__)
sempp::simd::vd _ZGVdN4v_exp(sempp::simd::vd);
#else
sempp::simd::vd _ZGVbN2v_exp(sempp::simd::vd);
#endif
}

namespace sempp::simd {

inline vd exp(vd x) {
#if defined(__AVX512F__)
  return _ZGVeN8v_exp(x);
#elif defined(__AVX2__)
  return _ZGVdN4v_exp(x);
#else
  return _ZGVbN2v_exp(x);
#endif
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
