#pragma once
// Counter-based random numbers (Random123 Philox4x64-10). A draw is a pure function of
// (seed, stream, step, id, sub-counter), so results do not depend on the thread count, the order
// of evaluation or a restart. Every stream used anywhere in sempp is listed here, once.
#include <Random123/philox.h>
#include <Random123/uniform.hpp>
#include <array>
#include <cstdint>

#include "sempp/core/xsimd.hpp"

namespace sempp::rng {

enum class Stream : std::uint64_t {
  BrownianNoise = 0,  // per element: thermal noise xi of Eq. 5
  Growth = 1,         // per cell: which element duplicates (growth from one element)
  Initialization = 2, // per element or cell: jitter of generated initial states
  Polarity = 3,       // per cell: rotational noise of an imposed polarity
  Remodeling = 4,     // per cell: which elements a migration or remodeling event picks
  CellCycle = 5,      // per cell and phase entry: phase durations; growth picks use Growth
  Signaling = 6,      // per cell: initial noise of the juxtacrine species
};

struct Key {
  std::uint64_t seed;
  Stream stream;
  std::uint64_t step;
  std::uint64_t id;  // element id, cell id, ...
};

// Four independent 64-bit words for (key, sub-counter).
inline std::array<std::uint64_t, 4> bits(const Key& k, std::uint64_t sub = 0) {
  r123::Philox4x64 gen;
  const r123::Philox4x64::ctr_type ctr{{k.step, k.id, static_cast<std::uint64_t>(k.stream), sub}};
  const r123::Philox4x64::key_type key{{k.seed, 0x5eaa11ceb0ddULL}};
  const auto out = gen(ctr, key);
  return {out[0], out[1], out[2], out[3]};
}

// Four independent standard normal deviates: two Box-Muller pairs (sin, cos)(pi u) sqrt(-2 ln v),
// u uniform in (-1, 1), v in (0, 1], evaluated together in one two-lane xsimd batch (the
// transcendental functions of the Brownian noise were 10 % of a step as four scalar calls).
inline std::array<double, 4> normals(const Key& k, std::uint64_t sub = 0) {
  using Pair = xsimd::make_sized_batch_t<double, 2>;
  const auto b = bits(k, sub);
  const double u[2] = {r123::uneg11<double>(b[0]), r123::uneg11<double>(b[2])};
  const double v[2] = {r123::u01<double>(b[1]), r123::u01<double>(b[3])};
  const auto [sine, cosine] = xsimd::sincos(Pair::load_unaligned(u) * Pair(3.141592653589793));
  const Pair r = xsimd::sqrt(Pair(-2.0) * xsimd::log(Pair::load_unaligned(v)));
  const Pair x = sine * r, y = cosine * r;
  return {x.get(0), y.get(0), x.get(1), y.get(1)};
}

// Four independent uniform deviates in (0, 1].
inline std::array<double, 4> uniforms(const Key& k, std::uint64_t sub = 0) {
  const auto b = bits(k, sub);
  return {r123::u01<double>(b[0]), r123::u01<double>(b[1]), r123::u01<double>(b[2]), r123::u01<double>(b[3])};
}

}  // namespace sempp::rng
