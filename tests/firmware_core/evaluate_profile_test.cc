// EvaluateProfile on hand-built descriptors: exact constant, the accel closed form, curvature.
#include "glidepath/profile/evaluate_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace glidepath {
namespace {

constexpr int64_t kOne = int64_t{1} << 40;
constexpr int32_t kTauOne = int32_t{1} << 30;
constexpr double kTauScale = 1073741824.0;
constexpr double kRateScale = 4294967296.0;

double Rate(RateQ32_32 r) { return static_cast<double>(r.raw()) / kRateScale; }

ProfilePiece Cubic(int32_t tau_start, int32_t width, int64_t c0, int64_t c1, int64_t c2,
                   int64_t c3) {
  ProfilePiece p{};
  p.tau_start = tau_start;
  p.shape = static_cast<uint8_t>(PieceShape::kCubic);
  p.inv_width = static_cast<int64_t>(((uint64_t{1} << 62) + static_cast<uint64_t>(width) / 2) /
                                     static_cast<uint64_t>(width));
  p.coeff[0] = c0;
  p.coeff[1] = c1;
  p.coeff[2] = c2;
  p.coeff[3] = c3;
  return p;
}

ProfileDesc Constant() {
  ProfileDesc d{};
  d.type = static_cast<uint8_t>(ProfileType::kConstant);
  d.piece_count = 1;
  d.pieces[0] = Cubic(0, kTauOne, 0, kOne, 0, 0);
  return d;
}

// accel, t1 = 1/4, t2 = 3/4 (v0 = 4/3); pieces in local x as the encoder would write them.
ProfileDesc Accel() {
  ProfileDesc d{};
  d.type = static_cast<uint8_t>(ProfileType::kAccel);
  d.piece_count = 3;
  const int32_t q = 1 << 28;
  const int64_t s1 = kOne / 6;
  d.pieces[0] = Cubic(0, q, 0, 0, s1, 0);
  d.pieces[1] = Cubic(q, 2 * q, s1, kOne - 2 * s1, 0, 0);
  d.pieces[2] = Cubic(3 * q, q, kOne - s1, 2 * s1, -s1, 0);
  return d;
}

double AccelExact(double t) {
  const double v0 = 4.0 / 3;
  if (t <= 0.25) return v0 * t * t / 0.5;
  if (t <= 0.75) return v0 * (t - 0.25) + v0 * 0.125;
  return 1 - v0 * (1 - t) * (1 - t) / 0.5;
}

TEST(EvaluateProfile, ConstantIsExact) {
  const ProfileDesc d = Constant();
  ASSERT_EQ(d.Validate(), Status::Ok());
  std::mt19937 rng(3);
  for (int i = 0; i < 10000; ++i) {
    const int32_t tau = static_cast<int32_t>(rng() % (static_cast<uint32_t>(kTauOne) + 1));
    const ProfileSample s = EvaluateProfile(d.view(), UnitQ2_30::FromRaw(tau));
    ASSERT_EQ(s.s.raw(), tau);
    ASSERT_EQ(s.ds_dtau.raw(), int64_t{1} << 32);
  }
}

TEST(EvaluateProfile, AccelMatchesItsClosedForm) {
  const ProfileDesc d = Accel();
  ASSERT_EQ(d.Validate(), Status::Ok());
  std::mt19937 rng(4);
  int32_t prev = 0;
  for (int32_t tau = 0; tau <= kTauOne; tau += 1 << 14) {
    const ProfileSample s = EvaluateProfile(d.view(), UnitQ2_30::FromRaw(tau));
    const double t = tau / kTauScale;
    ASSERT_NEAR(s.s.raw() / kTauScale, AccelExact(t), std::ldexp(1.0, -30)) << t;
    ASSERT_GE(s.s.raw(), prev);
    prev = s.s.raw();
    const double v0 = 4.0 / 3;
    const double rate = t < 0.25 ? v0 * t / 0.25 : (t < 0.75 ? v0 : v0 * (1 - t) / 0.25);
    ASSERT_NEAR(Rate(s.ds_dtau), rate, 1e-9) << t;
  }
  EXPECT_EQ(EvaluateProfile(d.view(), UnitQ2_30::FromRaw(kTauOne)).s.raw(), kTauOne);
  // On the breakpoint the starting piece is used: the cruise speed.
  EXPECT_NEAR(Rate(EvaluateProfile(d.view(), UnitQ2_30::FromRaw(1 << 28)).ds_dtau), 4.0 / 3, 1e-9);
}

TEST(EvaluateProfile, CurvatureOfAccel) {
  const ProfileDesc d = Accel();
  const Result<RateQ32_32> up = EvaluateProfileCurvature(d.view(), UnitQ2_30::FromRaw(1 << 27));
  ASSERT_TRUE(up.ok());
  EXPECT_NEAR(Rate(*up), 16.0 / 3, 1e-9);
  const Result<RateQ32_32> flat = EvaluateProfileCurvature(d.view(), UnitQ2_30::FromRaw(1 << 29));
  ASSERT_TRUE(flat.ok());
  EXPECT_EQ(flat->raw(), 0);
  const Result<RateQ32_32> down =
      EvaluateProfileCurvature(d.view(), UnitQ2_30::FromRaw(kTauOne - (1 << 20)));
  ASSERT_TRUE(down.ok());
  EXPECT_NEAR(Rate(*down), -16.0 / 3, 1e-9);
}

TEST(EvaluateProfile, CurvatureOverflowIsAStatus) {
  // s = x^2 / 2 over the first 2^-20 of tau: d2s/dtau2 = 2^40, beyond RateQ32_32.
  ProfileDesc d{};
  d.type = static_cast<uint8_t>(ProfileType::kTable);
  d.piece_count = 2;
  d.pieces[0] = Cubic(0, 1 << 10, 0, 0, kOne / 2, 0);
  d.pieces[1] = Cubic(1 << 10, kTauOne - (1 << 10), kOne / 2, kOne / 2, 0, 0);
  ASSERT_EQ(d.Validate(), Status::Ok());
  EXPECT_EQ(EvaluateProfileCurvature(d.view(), UnitQ2_30::FromRaw(100)).status(),
            Status::Overflow());
  EXPECT_TRUE(EvaluateProfileCurvature(d.view(), UnitQ2_30::FromRaw(1 << 20)).ok());
  // s and ds/dtau stay within their formats there: ds/dtau = x / width, up to 2^20.
  const ProfileSample s = EvaluateProfile(d.view(), UnitQ2_30::FromRaw((1 << 10) - 1));
  EXPECT_NEAR(Rate(s.ds_dtau), 1023.0 / 1024 * 1048576, 1e-3);
}

TEST(EvaluateProfile, SinePiecesMeetTheirNeighbours) {
  // ease with k1 = 1/4, k2 = 3/4: f = 1/pi + 1/2 + 1/pi; rise = (1/(2 pi)) / f.
  const double f = 2 * 0.25 / M_PI + 0.5 + 2 * 0.25 / M_PI;
  const int64_t rise = std::llround(0.5 / (M_PI * f) * static_cast<double>(kOne));
  ProfileDesc d{};
  d.type = static_cast<uint8_t>(ProfileType::kEase);
  d.piece_count = 3;
  const int32_t q = 1 << 28;
  d.pieces[0] = Cubic(0, q, 0, rise, 0, 0);
  d.pieces[0].shape = static_cast<uint8_t>(PieceShape::kSineRise);
  d.pieces[1] = Cubic(q, 2 * q, rise, kOne - 2 * rise, 0, 0);
  d.pieces[2] = Cubic(3 * q, q, kOne - rise, rise, 0, 0);
  d.pieces[2].shape = static_cast<uint8_t>(PieceShape::kSineFall);
  ASSERT_EQ(d.Validate(), Status::Ok());
  for (int32_t tau = 0; tau <= kTauOne; tau += 1 << 16) {
    const ProfileSample s = EvaluateProfile(d.view(), UnitQ2_30::FromRaw(tau));
    const double t = tau / kTauScale;
    double exact = 0, rate = 0;
    if (t <= 0.25) {
      exact = 0.5 / M_PI * (1 - std::cos(M_PI * t / 0.5)) / f;
      rate = std::sin(M_PI * t / 0.5) / f;
    } else if (t <= 0.75) {
      exact = (t - 0.25 + 0.5 / M_PI) / f;
      rate = 1 / f;
    } else {
      exact = (0.5 / M_PI * std::sin(M_PI * (t - 0.75) / 0.5) + 0.5 + 0.5 / M_PI) / f;
      rate = std::cos(M_PI * (t - 0.75) / 0.5) / f;
    }
    ASSERT_NEAR(s.s.raw() / kTauScale, exact, std::ldexp(1.0, -29)) << t;
    ASSERT_NEAR(Rate(s.ds_dtau), rate, 1e-9) << t;
  }
  EXPECT_EQ(EvaluateProfile(d.view(), UnitQ2_30::FromRaw(kTauOne)).s.raw(), kTauOne);
  const Result<RateQ32_32> bend = EvaluateProfileCurvature(d.view(), UnitQ2_30::FromRaw(0));
  ASSERT_TRUE(bend.ok());
  EXPECT_NEAR(Rate(*bend), M_PI / 0.5 / f, 1e-8);  // (pi/2)^2 rise / k1^2
}

}  // namespace
}  // namespace glidepath
