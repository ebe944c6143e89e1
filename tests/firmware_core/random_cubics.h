// Seeded random end conditions for segment and interpolator tests, spread over the admitted range.
#pragma once

#include <cstdint>
#include <random>

#include "glidepath/segment/axis_cubic.h"

namespace glidepath::testing {

// A segment length with log-uniform spread over [lo, hi] (both powers of two or not).
inline uint32_t RandomTicks(std::mt19937_64& rng, uint32_t lo, uint32_t hi) {
  int lo_bits = 0, hi_bits = 0;
  while ((uint32_t{2} << lo_bits) <= lo) ++lo_bits;
  while ((uint32_t{2} << hi_bits) <= hi) ++hi_bits;
  for (;;) {
    const int bits = lo_bits + static_cast<int>(rng() % static_cast<uint64_t>(hi_bits - lo_bits + 1));
    const uint64_t base = uint64_t{1} << bits;
    const uint64_t n = base + rng() % base;
    if (n >= lo && n <= hi) return static_cast<uint32_t>(n);
  }
}

// A signed value whose magnitude has a random bit length in [0, max_bits].
inline int64_t RandomMagnitude(std::mt19937_64& rng, int max_bits) {
  const int bits = static_cast<int>(rng() % static_cast<uint64_t>(max_bits + 1));
  const uint64_t mag = bits == 0 ? 0 : (rng() >> (64 - bits));
  const int64_t v = static_cast<int64_t>(mag);
  return (rng() & 1) ? -v : v;
}

struct HermiteInputs {
  PositionQ32_32 p0, p1;
  VelocityQ32_32 v0, v1;
  uint32_t ticks = 0;
};

// Positions anywhere in the admitted range (sometimes right at its edge), velocities scaled to the
// segment length so that both admitted and refused cases are common.
inline HermiteInputs RandomHermite(std::mt19937_64& rng, uint32_t ticks) {
  auto position = [&]() -> int64_t {
    if (rng() % 8 == 0) {
      const int64_t edge = kMaxPositionRaw - static_cast<int64_t>((rng() & 1) ? 0 : rng() >> 24);
      return (rng() & 1) ? edge : -edge;
    }
    int64_t p = RandomMagnitude(rng, 63);
    if (p > kMaxPositionRaw) p = kMaxPositionRaw;
    if (p < -kMaxPositionRaw) p = -kMaxPositionRaw;
    return p;
  };
  int log_n = 0;
  while ((uint32_t{2} << log_n) <= ticks) ++log_n;
  const int velocity_bits = 62 - log_n;
  HermiteInputs in;
  in.ticks = ticks;
  in.p0 = PositionQ32_32::FromRaw(position());
  in.p1 = (rng() % 4 == 0) ? in.p0 : PositionQ32_32::FromRaw(position());
  in.v0 = VelocityQ32_32::FromRaw(rng() % 8 == 0 ? 0 : RandomMagnitude(rng, velocity_bits));
  in.v1 = VelocityQ32_32::FromRaw(rng() % 8 == 0 ? 0 : RandomMagnitude(rng, velocity_bits));
  return in;
}

inline Result<AxisCubic> Build(const HermiteInputs& in) {
  return AxisCubic::FromHermite(in.p0, in.v0, in.p1, in.v1, in.ticks);
}

// The same integer polynomial as AxisCubic::PositionAt, in native 128-bit arithmetic (fast enough
// to check every tick of long segments).
inline __int128 NativePositionAt(const AxisCubic& c, uint32_t k) {
  const uint64_t kk = k;  // k <= 2^16, so C(k,3) fits 64 bits
  const uint64_t choose2 = kk * (kk - 1) / 2;
  const uint64_t choose3 = k < 3 ? 0 : choose2 * (kk - 2) / 3;
  return static_cast<__int128>(c.start_position().raw()) + static_cast<__int128>(c.d1()) * k +
         static_cast<__int128>(c.d2()) * static_cast<int64_t>(choose2) +
         static_cast<__int128>(c.d3()) * static_cast<int64_t>(choose3);
}

}  // namespace glidepath::testing
