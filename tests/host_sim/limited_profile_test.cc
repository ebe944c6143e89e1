// Trapezoid and S-curve: durations against closed forms and an independent bracketed solve, and
// sampled velocity, acceleration and jerk within the limits (relative slack 1e-9).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "glidepath/host/profiles/limited_motion.h"
#include "glidepath/host/profiles/profile.h"

namespace glidepath::host {
namespace {

constexpr double kSlack = 1e-9;

double TrapezoidDuration(double l, double v, double a) {
  return l >= v * v / a ? l / v + v / a : 2 * std::sqrt(l / a);
}

// The S-curve's shortest duration found another way: the acceleration time to a peak speed vp
// (a_max reached or not), and vp by bisection on the distance when v_max is out of reach.
double ScurveDurationByBisection(double l, double v, double a, double j) {
  auto ramp = [&](double vp) { return vp * j >= a * a ? vp / a + a / j : 2 * std::sqrt(vp / j); };
  if (v * ramp(v) <= l) return ramp(v) + l / v;
  double lo = 0, hi = v;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid * ramp(mid) < l ? lo : hi) = mid;
  }
  return 2 * ramp(0.5 * (lo + hi));
}

struct Peaks {
  double v = 0, a = 0, j = 0;
};

// Velocity, acceleration and (finite-difference) jerk of the physical move, sampled densely,
// plus the jerk each piece's cubic coefficient implies.
Peaks Sample(const Profile& p, int samples) {
  const double l = p.length(), t = p.duration_s();
  Peaks out;
  double prev_a = 0;
  for (int i = 0; i <= samples; ++i) {
    const ProfileState st = p.Evaluate(static_cast<double>(i) / samples);
    const double v = st.ds_dtau * l / t, a = st.d2s_dtau2 * l / (t * t);
    out.v = std::max(out.v, std::abs(v));
    out.a = std::max(out.a, std::abs(a));
    if (i > 0) out.j = std::max(out.j, std::abs(a - prev_a) / (t / samples));
    prev_a = a;
  }
  for (const ReferencePiece& piece : p.pieces()) {
    out.j = std::max(out.j, std::abs(6 * piece.c[3]) * l / (t * t * t));
  }
  return out;
}

double LogUniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

TEST(TrapezoidProfile, DurationIsTheClosedForm) {
  // Cruise: 100 / 20 + 20 / 50 = 5.4 s. Triangle: 2 sqrt(4 / 50).
  EXPECT_NEAR(Profile::Trapezoid(100, 20, 50).duration_s(), 5.4, 1e-15);
  EXPECT_NEAR(Profile::Trapezoid(4, 20, 50).duration_s(), 2 * std::sqrt(4.0 / 50), 1e-15);
  // The boundary L = v^2 / a: both forms give 2 v / a.
  EXPECT_NEAR(Profile::Trapezoid(8, 20, 50).duration_s(), 0.8, 1e-15);
  EXPECT_EQ(Profile::Trapezoid(0, 20, 50).duration_s(), 0);
}

TEST(TrapezoidProfile, RandomMovesAreShortestAndWithinLimits) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const double l = LogUniform(rng, 1e-4, 1e4), v = LogUniform(rng, 1e-2, 1e3),
                 a = LogUniform(rng, 1e-2, 1e5);
    SCOPED_TRACE(testing::Message() << "L " << l << " v " << v << " a " << a);
    const Profile p = Profile::Trapezoid(l, v, a);
    EXPECT_NEAR(p.duration_s(), TrapezoidDuration(l, v, a), 1e-13 * p.duration_s());
    EXPECT_EQ(p.min_duration_s(), p.duration_s());
    const Peaks peaks = Sample(p, 5000);
    EXPECT_LE(peaks.v, v * (1 + kSlack));
    EXPECT_LE(peaks.a, a * (1 + kSlack));
    // Shortest: it accelerates at a_max, and cruises at v_max whenever it cruises at all.
    EXPECT_GT(peaks.a, a * (1 - 1e-9));
    if (l >= v * v / a) {
      EXPECT_GT(peaks.v, v * (1 - 1e-9));
    }
    const Profile slow = p.WithDuration(1.7 * p.duration_s());
    const Peaks slow_peaks = Sample(slow, 2000);
    EXPECT_NEAR(slow_peaks.v, peaks.v / 1.7, 1e-9 * v);
    EXPECT_LE(slow_peaks.a, a / (1.7 * 1.7) * (1 + kSlack));
  }
}

TEST(ScurveProfile, EveryRegimeHasItsClosedForm) {
  struct Case {
    double l, v, a, j;
    double duration;
    bool v_reached, a_reached;
  };
  const Case cases[] = {
      // Both reached: Tj = 1, constant a for 1 s, v = 2 reached over 3 s; cruise (20 - 6) / 2.
      {20, 2, 1, 1, 2 * 3 + 7, true, true},
      // v reached, a not: v j = 1 < a^2 = 4, Tj = 1, ramps cover 2 * 1 = 2; cruise 8 / 1.
      {10, 1, 2, 1, 4 + 8, true, false},
      // a reached, v not: L = 10 >= 2 a^3 / j^2 = 2; vp^2 + vp - 10 = 0.
      {10, 100, 1, 1, 2 * ((-1 + std::sqrt(41.0)) / 2 + 1), false, true},
      // Neither: Tj = cbrt(L / (2 j)) = 1, duration 4 Tj.
      {2, 100, 100, 1, 4, false, false},
      // All three limits at their boundaries at once: v j = a^2 and L = v Ta = 2 a^3 / j^2.
      {2, 1, 1, 1, 4, true, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "L " << c.l << " v " << c.v << " a " << c.a << " j " << c.j);
    const LimitedMotion m = PlanScurveMotion(c.l, c.v, c.a, c.j);
    EXPECT_NEAR(m.duration, c.duration, 1e-14 * c.duration);
    EXPECT_NEAR(m.duration, ScurveDurationByBisection(c.l, c.v, c.a, c.j), 1e-12 * c.duration);
    EXPECT_EQ(m.peak_velocity == c.v, c.v_reached) << m.peak_velocity;
    EXPECT_EQ(std::abs(m.peak_acceleration - c.a) < 1e-15 * c.a, c.a_reached)
        << m.peak_acceleration;
    const Profile p = Profile::Scurve(c.l, c.v, c.a, c.j);
    EXPECT_EQ(p.duration_s(), m.duration);
    const Peaks peaks = Sample(p, 20000);
    EXPECT_NEAR(peaks.v, m.peak_velocity, 1e-9 * c.v);
    EXPECT_NEAR(peaks.a, m.peak_acceleration, c.j * m.duration / 20000);  // one sample step
    EXPECT_LE(peaks.j, c.j * (1 + kSlack));
  }
}

TEST(ScurveProfile, RandomMovesAreShortestAndWithinLimits) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const double l = LogUniform(rng, 1e-4, 1e4), v = LogUniform(rng, 1e-2, 1e3),
                 a = LogUniform(rng, 1e-2, 1e4), j = LogUniform(rng, 1e-1, 1e6);
    SCOPED_TRACE(testing::Message() << "L " << l << " v " << v << " a " << a << " j " << j);
    const Profile p = Profile::Scurve(l, v, a, j);
    EXPECT_NEAR(p.duration_s(), ScurveDurationByBisection(l, v, a, j), 1e-12 * p.duration_s());
    const Peaks peaks = Sample(p, 5000);
    EXPECT_LE(peaks.v, v * (1 + kSlack));
    EXPECT_LE(peaks.a, a * (1 + kSlack));
    EXPECT_LE(peaks.j, j * (1 + kSlack));
    // Never shorter than the trapezoid with the same v and a (jerk only adds time).
    EXPECT_GE(p.duration_s(), Profile::Trapezoid(l, v, a).duration_s() * (1 - 1e-12));
    const Profile slow = p.WithDuration(1.3 * p.duration_s());
    const Peaks slow_peaks = Sample(slow, 2000);
    EXPECT_LE(slow_peaks.v, v / 1.3 * (1 + kSlack));
    EXPECT_LE(slow_peaks.a, a / (1.3 * 1.3) * (1 + kSlack));
    EXPECT_LE(slow_peaks.j, j / (1.3 * 1.3 * 1.3) * (1 + kSlack));
  }
}

TEST(ScurveProfile, DurationIsContinuousAcrossRegimes) {
  // Around L = 2 a^3 / j^2 (a_max just reached) and L = v Ta (v_max just reached).
  const double v = 3, a = 2, j = 4;
  for (double boundary : {2 * a * a * a / (j * j), v * (v / a + a / j)}) {
    const double below = Profile::Scurve(boundary * (1 - 1e-12), v, a, j).duration_s();
    const double above = Profile::Scurve(boundary * (1 + 1e-12), v, a, j).duration_s();
    EXPECT_NEAR(below, above, 1e-10 * above) << boundary;
  }
}

TEST(ScurveProfile, ApproachesTheTrapezoidAsJerkGrows) {
  for (double l : {0.5, 50.0}) {
    const double trapezoid = Profile::Trapezoid(l, 10, 20).duration_s();
    const double scurve = Profile::Scurve(l, 10, 20, 1e9).duration_s();
    EXPECT_NEAR(scurve, trapezoid, 1e-6 * trapezoid) << l;
  }
}

TEST(ScurveProfile, IsTwiceContinuouslyDifferentiable) {
  const Profile p = Profile::Scurve(20, 2, 1, 1);
  const auto& pieces = p.pieces();
  EXPECT_EQ(pieces.size(), 7u);
  for (size_t k = 0; k + 1 < pieces.size(); ++k) {
    const double b = pieces[k].tau_end;
    const ProfileState left = EvaluateReferencePiece(pieces[k], b);
    const ProfileState right = EvaluateReferencePiece(pieces[k + 1], b);
    EXPECT_NEAR(left.s, right.s, 1e-15);
    EXPECT_NEAR(left.ds_dtau, right.ds_dtau, 1e-13);
    EXPECT_NEAR(left.d2s_dtau2, right.d2s_dtau2, 1e-12);
  }
  EXPECT_EQ(p.Evaluate(0).ds_dtau, 0);
  EXPECT_EQ(p.Evaluate(1).ds_dtau, 0);
  EXPECT_EQ(p.Evaluate(0).d2s_dtau2, 0);
  EXPECT_EQ(p.Evaluate(1).d2s_dtau2, 0);
}

}  // namespace
}  // namespace glidepath::host
