// Reference profiles: ends, continuity, monotonicity and the seed's closed forms for each type.
#include "glidepath/host/profiles/profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "glidepath/host/profiles/build_profile.h"

namespace glidepath::host {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The checks every profile must pass: s(0) = 0, s(1) = 1, value and slope continuous at every
// interior breakpoint (one-sided limits from both pieces), non-decreasing on a dense grid.
void CheckInvariants(const Profile& p, bool c2 = false) {
  EXPECT_EQ(p.Evaluate(0).s, 0);
  EXPECT_EQ(p.Evaluate(1).s, 1);
  const auto& pieces = p.pieces();
  ASSERT_FALSE(pieces.empty());
  EXPECT_NEAR(EvaluateReferencePiece(pieces.front(), 0).s, 0, 1e-15);
  EXPECT_NEAR(EvaluateReferencePiece(pieces.back(), 1).s, 1, 1e-15);
  EXPECT_EQ(pieces.front().tau_begin, 0);
  EXPECT_EQ(pieces.back().tau_end, 1);
  double scale = 0;  // the largest slope, for relative tolerances
  for (int i = 0; i <= 1000; ++i) scale = std::max(scale, p.Evaluate(i / 1000.0).ds_dtau);
  for (size_t k = 0; k + 1 < pieces.size(); ++k) {
    SCOPED_TRACE(k);
    const double b = pieces[k].tau_end;
    EXPECT_EQ(b, pieces[k + 1].tau_begin);
    const ProfileState left = EvaluateReferencePiece(pieces[k], b);
    const ProfileState right = EvaluateReferencePiece(pieces[k + 1], b);
    EXPECT_NEAR(left.s, right.s, 1e-14);
    EXPECT_NEAR(left.ds_dtau, right.ds_dtau, 1e-12 * scale);
    if (c2) {
      EXPECT_NEAR(left.d2s_dtau2, right.d2s_dtau2, 1e-9 * scale);
    }
  }
  double prev = 0;
  for (int i = 0; i <= 100000; ++i) {
    const ProfileState st = p.Evaluate(i / 100000.0);
    ASSERT_GE(st.s, prev - 1e-15) << i;
    ASSERT_GE(st.ds_dtau, -1e-12 * scale) << i;
    ASSERT_LE(st.s, 1.0);
    prev = st.s;
  }
  // ds/dtau is the derivative of s: central differences agree away from breakpoints.
  for (int i = 1; i < 1000; ++i) {
    const double t = (i + 0.37) / 1000.0, h = 1e-7;
    bool near_break = false;
    for (const auto& piece : pieces) near_break |= std::abs(t - piece.tau_begin) < 2 * h;
    if (near_break) continue;
    const double fd = (p.Evaluate(t + h).s - p.Evaluate(t - h).s) / (2 * h);
    ASSERT_NEAR(fd, p.Evaluate(t).ds_dtau, 1e-6 * (1 + scale)) << t;
    const double fd2 = (p.Evaluate(t + h).ds_dtau - p.Evaluate(t - h).ds_dtau) / (2 * h);
    ASSERT_NEAR(fd2, p.Evaluate(t).d2s_dtau2, 1e-4 * (1 + scale * scale)) << t;
  }
}

TEST(ConstantProfile, IsTheIdentity) {
  const Profile p = Profile::Constant(3);
  CheckInvariants(p);
  EXPECT_EQ(p.duration_s(), 3);
  for (double t : {0.0, 0.1, 0.5, 0.77, 1.0}) {
    EXPECT_DOUBLE_EQ(p.Evaluate(t).s, t);
    EXPECT_EQ(p.Evaluate(t).ds_dtau, 1);
    EXPECT_EQ(p.Evaluate(t).d2s_dtau2, 0);
  }
}

// The seed's three pieces, written out independently of the implementation.
double SeedEase(double t, double k1, double k2) {
  const double f = 2 * k1 / kPi + k2 - k1 + 2 * (1 - k2) / kPi;
  if (k1 > 0 && t <= k1) return 2 * k1 / kPi * (std::sin((t / k1 - 1) * kPi / 2) + 1) / f;
  if (t <= k2) return (t + 2 * k1 / kPi - k1) / f;
  return (2 * (1 - k2) / kPi * std::sin(kPi * (t - k2) / (2 * (1 - k2))) + k2 - k1 + 2 * k1 / kPi) /
         f;
}

TEST(EaseProfile, MatchesTheSeedAndCruisesAtOneOverF) {
  const double cases[][2] = {{0.2, 0.8}, {0.1, 0.3}, {0.5, 0.5}, {0, 0.6},        {0.4, 1},
                             {0, 1},     {0, 0},     {1, 1},     {1e-6, 1 - 1e-6}};
  for (const auto& c : cases) {
    const double k1 = c[0], k2 = c[1];
    SCOPED_TRACE(testing::Message() << "k1 " << k1 << " k2 " << k2);
    const Profile p = Profile::Ease(k1, k2, 8);
    CheckInvariants(p);
    const double f = 2 * k1 / kPi + k2 - k1 + 2 * (1 - k2) / kPi;
    for (int i = 0; i <= 1000; ++i) {
      const double t = i / 1000.0;
      EXPECT_NEAR(p.Evaluate(t).s, SeedEase(t, k1, k2), 1e-14);
      if (t > k1 && t < k2) {
        EXPECT_NEAR(p.Evaluate(t).ds_dtau, 1 / f, 1e-14);
      }
    }
    // Starts and ends at rest where there is an ease piece.
    if (k1 > 0) {
      EXPECT_NEAR(p.Evaluate(0).ds_dtau, 0, 1e-12);
    }
    if (k2 < 1) {
      EXPECT_NEAR(p.Evaluate(1).ds_dtau, 0, 1e-12);
    }
  }
}

// The seed's s1, s2, s3 with the v0 that NOTES derives.
double SeedAccel(double t, double t1, double t2) {
  const double v0 = 2 / (1 + t2 - t1);
  if (t1 > 0 && t <= t1) return v0 * t * t / (2 * t1);
  if (t <= t2) return v0 * (t - t1) + v0 * t1 / 2;
  return v0 * (t - t2) * (1 - (t - t2) / (2 * (1 - t2))) + v0 * (t2 - t1) + v0 * t1 / 2;
}

TEST(AccelProfile, MatchesTheSeedAndCruisesAtV0) {
  const double cases[][2] = {{0.25, 0.75}, {0.1, 0.9}, {0.3, 0.3}, {0, 0.5},
                             {0.5, 1},     {0, 1},     {0, 0},     {1, 1}};
  for (const auto& c : cases) {
    const double t1 = c[0], t2 = c[1];
    SCOPED_TRACE(testing::Message() << "t1 " << t1 << " t2 " << t2);
    const Profile p = Profile::Accel(t1, t2, 5);
    CheckInvariants(p);
    const double v0 = 2 / (1 + t2 - t1);
    for (int i = 0; i <= 1000; ++i) {
      const double t = i / 1000.0;
      EXPECT_NEAR(p.Evaluate(t).s, SeedAccel(t, t1, t2), 1e-14);
      if (t > t1 && t < t2) {
        EXPECT_NEAR(p.Evaluate(t).ds_dtau, v0, 1e-14);
      }
      if (t < t1) {
        EXPECT_NEAR(p.Evaluate(t).d2s_dtau2, v0 / t1, 1e-12);
      }
      if (t > t2) {
        EXPECT_NEAR(p.Evaluate(t).d2s_dtau2, -v0 / (1 - t2), 1e-12);
      }
    }
    EXPECT_NEAR(p.Evaluate(t1).ds_dtau, v0, 1e-14);
  }
}

TEST(TableProfile, InterpolatesMonotonically) {
  const std::vector<TablePoint> points = {{0, 0},       {0.1, 0.02}, {0.3, 0.3}, {0.4, 0.3},
                                          {0.45, 0.31}, {0.7, 0.95}, {1, 1}};
  const Profile p = Profile::Table(points, 4);
  CheckInvariants(p);
  // Knots sit on the core's 2^-30 grid of tau; the curve passes through each point there.
  for (const TablePoint& pt : points) {
    const double knot = std::round(pt.tau * 1073741824.0) / 1073741824.0;
    EXPECT_LE(std::abs(knot - pt.tau), std::ldexp(1.0, -31));
    EXPECT_NEAR(p.Evaluate(knot).s, pt.s, 1e-15);
  }
  EXPECT_EQ(p.pieces()[1].tau_begin, std::round(0.1 * 1073741824.0) / 1073741824.0);
  // A flat interval stays flat: no overshoot around it.
  for (int i = 0; i <= 100; ++i) EXPECT_NEAR(p.Evaluate(0.3 + 0.1 * i / 100).s, 0.3, 1e-15);
}

TEST(TableProfile, ReproducesAStraightLine) {
  const Profile p = Profile::Table({{0, 0}, {0.25, 0.25}, {0.625, 0.625}, {1, 1}}, 1);
  for (int i = 0; i <= 100; ++i) {
    EXPECT_NEAR(p.Evaluate(i / 100.0).s, i / 100.0, 1e-15);
    EXPECT_NEAR(p.Evaluate(i / 100.0).ds_dtau, 1, 1e-14);
  }
}

TEST(TableProfile, RandomMonotoneDataStaysMonotone) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 40);
    std::vector<double> taus(n), ss(n);
    for (int i = 0; i < n; ++i) {
      taus[i] = u(rng);
      ss[i] = u(rng) < 0.2 ? 0.0 : u(rng) * u(rng);  // some flats, some steep jumps
    }
    std::sort(taus.begin(), taus.end());
    for (int i = 1; i < n; ++i) ss[i] += ss[i - 1];
    std::vector<TablePoint> points;
    for (int i = 0; i < n; ++i) {
      const double tau = i == 0 ? 0 : (i == n - 1 ? 1 : taus[i]);
      const double s = ss[n - 1] == 0 ? tau : (i == n - 1 ? 1 : ss[i] / ss[n - 1]);
      if (!points.empty() && tau - points.back().tau < 1e-3) continue;
      points.push_back({tau, s});
    }
    if (points.back().tau != 1) points.push_back({1, 1});
    points.back() = {1, 1};
    points.front() = {0, 0};
    SCOPED_TRACE(trial);
    CheckInvariants(Profile::Table(points, 1));
  }
}

TEST(TableProfile, RefusesNonMonotoneData) {
  EXPECT_THROW(Profile::Table({{0, 0}, {0.5, 0.6}, {0.6, 0.5}, {1, 1}}, 1), std::invalid_argument);
  EXPECT_THROW(Profile::Table({{0, 0}, {0.5, 0.6}, {0.4, 0.7}, {1, 1}}, 1), std::invalid_argument);
}

TEST(LimitedProfiles, PassTheCommonChecks) {
  // Cruise and triangle trapezoids; S-curves in each regime (C2: acceleration continuous too).
  CheckInvariants(Profile::Trapezoid(100, 20, 50));
  CheckInvariants(Profile::Trapezoid(4, 20, 50));
  CheckInvariants(Profile::Trapezoid(1e-6, 1e3, 1e-2));
  const double scurves[][4] = {
      {20, 2, 1, 1}, {10, 1, 2, 1}, {10, 100, 1, 1}, {2, 100, 100, 1}, {1e3, 250, 1500, 2e4}};
  for (const auto& c : scurves) {
    SCOPED_TRACE(testing::Message()
                 << "L " << c[0] << " v " << c[1] << " a " << c[2] << " j " << c[3]);
    CheckInvariants(Profile::Scurve(c[0], c[1], c[2], c[3]), /*c2=*/true);
  }
}

TEST(Profile, RefusesBadParameters) {
  EXPECT_THROW(Profile::Ease(0.6, 0.5, 1), std::invalid_argument);
  EXPECT_THROW(Profile::Ease(-0.1, 0.5, 1), std::invalid_argument);
  EXPECT_THROW(Profile::Accel(0.1, 1.5, 1), std::invalid_argument);
  EXPECT_THROW(Profile::Accel(0.1, 0.5, 0), std::invalid_argument);
  EXPECT_THROW(Profile::Constant(std::nan("")), std::invalid_argument);
  EXPECT_THROW(Profile::Trapezoid(1, 0, 1), std::invalid_argument);
  EXPECT_THROW(Profile::Trapezoid(-1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Profile::Scurve(1, 1, 1, -1), std::invalid_argument);
  EXPECT_THROW(Profile::Scurve(1, 1, INFINITY, 1), std::invalid_argument);
}

TEST(Profile, WithDurationKeepsTheShape) {
  const Profile ease = Profile::Ease(0.2, 0.8, 8).WithDuration(11);
  EXPECT_EQ(ease.duration_s(), 11);
  EXPECT_EQ(ease.Evaluate(0.3).s, Profile::Ease(0.2, 0.8, 8).Evaluate(0.3).s);
  const Profile trap = Profile::Trapezoid(100, 20, 50);
  EXPECT_GT(trap.min_duration_s(), 0);
  EXPECT_EQ(trap.duration_s(), trap.min_duration_s());
  const Profile slow = trap.WithDuration(2 * trap.duration_s());
  EXPECT_EQ(slow.min_duration_s(), trap.min_duration_s());
  EXPECT_EQ(slow.Evaluate(0.4).ds_dtau, trap.Evaluate(0.4).ds_dtau);
  EXPECT_THROW(trap.WithDuration(0.99 * trap.duration_s()), std::invalid_argument);
  EXPECT_THROW(Profile::Scurve(1, 1, 1, 1).WithDuration(0.5), std::invalid_argument);
}

TEST(BuildProfile, DispatchesOnTheSpec) {
  ProfileSpec spec;
  spec.type = ProfileType::kScurve;
  spec.v_max = 2;
  spec.a_max = 3;
  spec.j_max = 4;
  const Profile p = BuildProfile(spec, 10);
  EXPECT_EQ(p.type(), ProfileType::kScurve);
  EXPECT_EQ(p.length(), 10);
  EXPECT_EQ(p.duration_s(), Profile::Scurve(10, 2, 3, 4).duration_s());
  spec = ProfileSpec{};
  spec.type = ProfileType::kAccel;
  spec.t1 = 0.2;
  spec.t2 = 0.6;
  spec.duration_s = 2;
  EXPECT_EQ(BuildProfile(spec, 10).Evaluate(0.5).s, Profile::Accel(0.2, 0.6, 2).Evaluate(0.5).s);
}

}  // namespace
}  // namespace glidepath::host
