// base/wide.h: the 128x64 product and the rounding 128/64 division, against the compiler's __int128.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "glidepath/base/wide.h"

namespace glidepath {
namespace {

__int128 Native(Int128 v) {
  return static_cast<__int128>((static_cast<unsigned __int128>(static_cast<uint64_t>(v.hi)) << 64) |
                               v.lo);
}
Int128 FromNative(__int128 v) {
  return Int128{static_cast<int64_t>(v >> 64), static_cast<uint64_t>(v)};
}

// A value with a random bit length, so that small and large magnitudes are both common.
__int128 RandomWide(std::mt19937_64& rng, int max_bits) {
  const int bits = static_cast<int>(rng() % static_cast<uint64_t>(max_bits)) + 1;
  unsigned __int128 v = (static_cast<unsigned __int128>(rng()) << 64) | rng();
  v = bits >= 128 ? v : v & ((static_cast<unsigned __int128>(1) << bits) - 1);
  const __int128 s = static_cast<__int128>(v);
  return (rng() & 1) ? -s : s;
}

// Division rounded to nearest with ties away from zero, in native arithmetic.
__int128 NativeDivRound(__int128 num, uint64_t den) {
  const bool negative = num < 0;
  const unsigned __int128 mag = static_cast<unsigned __int128>(negative ? -num : num);
  unsigned __int128 q = mag / den;
  const unsigned __int128 r = mag % den;
  if (r >= den - r) ++q;
  return negative ? -static_cast<__int128>(q) : static_cast<__int128>(q);
}

TEST(WideDiv, MatchesNativeDivisionWithTiesAwayFromZero) {
  std::mt19937_64 rng(7301);
  for (int i = 0; i < 300000; ++i) {
    const __int128 num = RandomWide(rng, 120);
    uint64_t den = static_cast<uint64_t>(RandomWide(rng, 64));
    if (den == 0) den = 1;
    ASSERT_EQ(Native(DivRound(FromNative(num), den)), NativeDivRound(num, den))
        << static_cast<double>(num) << " / " << den;
  }
}

TEST(WideDiv, ExactTiesRoundAwayFromZero) {
  EXPECT_EQ(Native(DivRound(Int128::FromInt64(5), 2)), 3);
  EXPECT_EQ(Native(DivRound(Int128::FromInt64(-5), 2)), -3);
  EXPECT_EQ(Native(DivRound(Int128::FromInt64(7), 4)), 2);    // 1.75
  EXPECT_EQ(Native(DivRound(Int128::FromInt64(-7), 4)), -2);
  EXPECT_EQ(Native(DivRound(Int128::FromInt64(-5), 4)), -1);  // -1.25
  const __int128 big = static_cast<__int128>(1) << 100;
  EXPECT_EQ(Native(DivRound(FromNative(big + 3), 6)), NativeDivRound(big + 3, 6));
  EXPECT_EQ(Native(DivRound(FromNative(-big), UINT64_MAX)), NativeDivRound(-big, UINT64_MAX));
}

TEST(WideMul, Int128TimesInt64MatchesNative) {
  std::mt19937_64 rng(7302);
  for (int i = 0; i < 300000; ++i) {
    const int bits_a = static_cast<int>(rng() % 63) + 1;
    const __int128 a = RandomWide(rng, bits_a);
    const int64_t b = static_cast<int64_t>(RandomWide(rng, 126 - bits_a > 63 ? 63 : 126 - bits_a));
    ASSERT_EQ(Native(MulS128S64(FromNative(a), b)), a * b);
  }
  const __int128 wide = (static_cast<__int128>(1) << 80) + 12345;
  EXPECT_EQ(Native(MulS128S64(FromNative(-wide), -1000)), wide * 1000);
  EXPECT_EQ(Native(MulS128S64(FromNative(wide), INT64_MIN / (int64_t{1} << 20))),
            wide * (INT64_MIN / (int64_t{1} << 20)));
}

}  // namespace
}  // namespace glidepath
