// QuarterSine: at least 24 bits (measured: 34) against sin(pi x / 2), exact ends, monotone.
#include "glidepath/profile/quarter_sine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace glidepath {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int64_t kOneQ32 = int64_t{1} << 32;
constexpr int64_t kOneQ40 = int64_t{1} << 40;

TEST(QuarterSine, ExactAtTheEnds) {
  EXPECT_EQ(QuarterSine(LocalQ32_32::FromRaw(0)).raw(), 0);
  EXPECT_EQ(QuarterSine(LocalQ32_32::FromRaw(kOneQ32)).raw(), kOneQ40);
  // Outside [0, 1] it clamps.
  EXPECT_EQ(QuarterSine(LocalQ32_32::FromRaw(-5)).raw(), 0);
  EXPECT_EQ(QuarterSine(LocalQ32_32::FromRaw(kOneQ32 + 7)).raw(), kOneQ40);
}

TEST(QuarterSine, AtLeast24BitsAndMonotoneOnADenseGrid) {
  double worst = 0;
  int64_t prev = -1;
  const int64_t steps = int64_t{1} << 20;
  for (int64_t i = 0; i <= steps; ++i) {
    const int64_t x =
        i * (kOneQ32 / steps) + (i == steps ? 0 : (i * 2654435761) % (kOneQ32 / steps));
    const int64_t s = QuarterSine(LocalQ32_32::FromRaw(x)).raw();
    const double exact = std::sin(kPi / 2 * static_cast<double>(x) / static_cast<double>(kOneQ32));
    worst =
        std::max(worst, std::abs(static_cast<double>(s) / static_cast<double>(kOneQ40) - exact));
    ASSERT_GE(s, prev) << x;
    ASSERT_LE(s, kOneQ40);
    prev = s;
  }
  EXPECT_LE(worst, std::ldexp(1.0, -24));  // the requirement
  EXPECT_LE(worst, 6e-11);                 // what the degree-11 fit gives (2^-34)
  std::printf("  QuarterSine: max error %.3g = 2^%.2f\n", worst, std::log2(worst));
}

}  // namespace
}  // namespace glidepath
