// Curve: fixed-point Horner evaluation against long double, exact joins, argument checks.
#include <gtest/gtest.h>

#include <stdint.h>

#include <cmath>
#include <random>
#include <vector>

#include "glidepath/curve/curve.h"

namespace glidepath {
namespace {

constexpr long double kQ24 = 16777216.0L;

long double Exact(const CurveCoeffs& c, int32_t u_raw) {
  const long double u = static_cast<long double>(u_raw) / 1073741824.0L;
  return (((static_cast<long double>(c.a) * u + static_cast<long double>(c.b)) * u + static_cast<long double>(c.c)) * u +
          static_cast<long double>(c.d)) /
         kQ24;
}

long double ExactSlope(const CurveCoeffs& c, int32_t u_raw) {
  const long double u = static_cast<long double>(u_raw) / 1073741824.0L;
  return ((3.0L * static_cast<long double>(c.a) * u + 2.0L * static_cast<long double>(c.b)) * u +
          static_cast<long double>(c.c)) /
         kQ24;
}

// A random valid piece: a Bezier hull inside +-2^30 counts, in Q40.24.
CurveCoeffs RandomPiece(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coordinate(-1073741824.0, 1073741824.0);
  double p[4];
  for (double& x : p) x = coordinate(rng) * std::pow(2.0, -static_cast<double>(rng() % 30));
  const auto q24 = [](double counts) { return static_cast<int64_t>(std::llround(counts * 16777216.0)); };
  return CurveCoeffs{q24((p[3] - p[0]) + 3.0 * (p[1] - p[2])), q24(3.0 * (p[0] - 2.0 * p[1] + p[2])),
                     q24(3.0 * (p[1] - p[0])), q24(p[0])};
}

TEST(Curve, HornerIsWithinTwoToTheMinus22Counts) {
  std::mt19937_64 rng(4);
  long double worst = 0, worst_slope = 0;
  for (int i = 0; i < 20000; ++i) {
    const CurveCoeffs c = RandomPiece(rng);
    ASSERT_EQ(c.Validate(), Status::Ok());
    const int32_t u = static_cast<int32_t>(rng() % (uint64_t{1} << 30 | 1));
    const long double got = static_cast<long double>(EvaluatePosition(c, UnitQ2_30::FromRaw(u)).raw()) / 4294967296.0L;
    worst = std::max(worst, std::fabs(got - Exact(c, u)));
    const long double slope = static_cast<long double>(EvaluateDerivative(c, UnitQ2_30::FromRaw(u)).raw()) / kQ24;
    worst_slope = std::max(worst_slope, std::fabs(slope - ExactSlope(c, u)));
  }
  EXPECT_LE(worst, std::ldexp(1.0L, -22));
  EXPECT_LE(worst_slope, std::ldexp(1.0L, -22));
}

// Horner's steps, (p u) / 2^30 rounded (ties away from zero) plus q, bit for bit against native
// 128-bit arithmetic: random pieces, both ends of u, and ties (u a power of two below 2^30).
TEST(Curve, HornerStepsAreTheExactRoundedProducts) {
  const auto step = [](int64_t p, int32_t u, int64_t q) {
    const __int128 x = static_cast<__int128>(p) * u;
    const __int128 half = static_cast<__int128>(1) << 29;
    return static_cast<int64_t>((x < 0 ? -((-x + half) >> 30) : (x + half) >> 30) + q);
  };
  std::mt19937_64 rng(17017);
  for (int i = 0; i < 100000; ++i) {
    const CurveCoeffs c = RandomPiece(rng);
    int32_t u = static_cast<int32_t>(rng() % (uint64_t{1} << 30 | 1));
    if (i % 4 == 1) u = int32_t{1} << (rng() % 31);
    if (i % 16 == 3) u = 0;
    const int64_t want = step(step(step(c.a, u, c.b), u, c.c), u, c.d) * 256;
    ASSERT_EQ(EvaluatePosition(c, UnitQ2_30::FromRaw(u)).raw(), want) << i;
    const int64_t slope = step(step(3 * c.a, u, 2 * c.b), u, c.c);
    ASSERT_EQ(EvaluateDerivative(c, UnitQ2_30::FromRaw(u)).raw(), slope) << i;
  }
}

TEST(Curve, EndsAreExact) {
  const CurveCoeffs c{-123456789012345, 98765432109876, 5555555555555, -4444444444444};
  EXPECT_EQ(EvaluatePosition(c, UnitQ2_30::FromRaw(0)).raw(), c.d * 256);
  EXPECT_EQ(EvaluatePosition(c, UnitQ2_30::FromRaw(int32_t{1} << 30)).raw(), (c.a + c.b + c.c + c.d) * 256);
  EXPECT_EQ(EvaluateDerivative(c, UnitQ2_30::FromRaw(0)).raw(), c.c);
}

TEST(Curve, ViewChecksRecordsAndArguments) {
  std::mt19937_64 rng(5);
  std::vector<CurveCoeffs> coeffs;
  for (int i = 0; i < 6; ++i) coeffs.push_back(RandomPiece(rng));
  const Span<const CurveCoeffs> all(coeffs.data(), coeffs.size());
  EXPECT_EQ(Curve::Create(CurveDesc{3, 2}, all).status(), Status::Ok());
  EXPECT_EQ(Curve::Create(CurveDesc{2, 2}, all).status(), Status::CorruptData());  // size mismatch
  EXPECT_EQ(Curve::Create(CurveDesc{6, 0}, all).status(), Status::CorruptData());
  std::vector<CurveCoeffs> bad = coeffs;
  bad[4].d = int64_t{1} << 58;  // 2^34 counts: outside the int32 range
  EXPECT_EQ(Curve::Create(CurveDesc{3, 2}, Span<const CurveCoeffs>(bad.data(), bad.size())).status(),
            Status::CorruptData());

  const Curve curve = *Curve::Create(CurveDesc{3, 2}, all);
  PositionQ32_32 out[2];
  CurveSlopeQ40_24 slope[2];
  const UnitQ2_30 half = UnitQ2_30::FromRaw(int32_t{1} << 29);
  ASSERT_EQ(curve.Position(2, half, out), Status::Ok());
  EXPECT_EQ(out[1], EvaluatePosition(coeffs[5], half));
  ASSERT_EQ(curve.Derivative(1, half, slope), Status::Ok());
  EXPECT_EQ(slope[0], EvaluateDerivative(coeffs[2], half));
  EXPECT_EQ(curve.Position(3, half, out), Status::OutOfRange());
  EXPECT_EQ(curve.Position(0, UnitQ2_30::FromRaw((int32_t{1} << 30) + 1), out), Status::InvalidArgument());
  EXPECT_EQ(curve.Position(0, UnitQ2_30::FromRaw(-1), out), Status::InvalidArgument());
  EXPECT_EQ(curve.Position(0, half, Span<PositionQ32_32>(out, 1)), Status::InvalidArgument());
}

}  // namespace
}  // namespace glidepath
