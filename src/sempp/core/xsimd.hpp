#pragma once
// xsimd (header-only SIMD wrappers, Debian's libxsimd-dev), included once for the project: GCC 12
// warns about _mm512_undefined_pd inside its own intrinsics headers (a false positive).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <xsimd/xsimd.hpp>
#pragma GCC diagnostic pop
#else
#include <xsimd/xsimd.hpp>
#endif
