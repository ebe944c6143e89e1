// The reference profiles: closed-form pieces for each type, evaluated in double precision.
#include "glidepath/host/profiles/profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "glidepath/host/profiles/limited_motion.h"
#include "glidepath/host/profiles/monotone_cubic.h"
#include "glidepath/host/profiles/table_check.h"

namespace glidepath::host {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = kPi / 2;
constexpr double kTauGrid = 1073741824.0;  // 2^30: the core's UnitQ2_30

void RequireDuration(double duration_s) {
  if (!std::isfinite(duration_s) || !(duration_s > 0)) {
    throw std::invalid_argument("a profile's duration must be finite and greater than 0");
  }
}

void RequireFractions(double lo, double hi, const char* lo_name, const char* hi_name) {
  if (!(lo >= 0 && lo <= hi && hi <= 1)) {
    throw std::invalid_argument(std::string("need 0 <= ") + lo_name + " <= " + hi_name + " <= 1");
  }
}

ReferencePiece Polynomial(double begin, double end, double anchor, double c0, double c1,
                          double c2 = 0, double c3 = 0) {
  ReferencePiece p;
  p.tau_begin = begin;
  p.tau_end = end;
  p.shape = ReferenceShape::kPolynomial;
  p.anchor = anchor;
  p.c[0] = c0;
  p.c[1] = c1;
  p.c[2] = c2;
  p.c[3] = c3;
  return p;
}

ReferencePiece Sine(ReferenceShape shape, double begin, double end, double value,
                    double amplitude) {
  ReferencePiece p;
  p.tau_begin = begin;
  p.tau_end = end;
  p.shape = shape;
  p.c[0] = value;
  p.c[1] = amplitude;
  return p;
}

// The move's kinematics, normalized: s = x / L and tau = t / T, so ds/dtau = v T / L, and the
// Taylor coefficients in tau follow from those in t.
ReferencePiece PhasePiece(double begin, double end, double anchor, double x, double v, double a,
                          double jerk, const LimitedMotion& m) {
  const double t = m.duration, l = m.length;
  return Polynomial(begin, end, anchor, x / l, v * t / l, a * t * t / (2 * l),
                    jerk * t * t * t / (6 * l));
}

// Pieces of a symmetric rest-to-rest move: the first half (and the cruise) integrated forwards
// and anchored at their starts, the second half as the mirror image s(tau) = 1 - s(1 - tau)
// anchored at their ends, so that s(1) = 1 exactly. Phases of zero duration are left out.
std::vector<ReferencePiece> MotionPieces(const LimitedMotion& m) {
  const size_t n = m.phases.size();
  const size_t middle = n / 2;
  std::vector<double> start_tau(n + 1, 0), start_x(n, 0), start_v(n, 0);
  double x = 0, v = 0, t = 0;
  for (size_t p = 0; p <= middle; ++p) {
    const MotionPhase& ph = m.phases[p];
    start_tau[p] = t / m.duration;
    start_x[p] = x;
    start_v[p] = v;
    const double d = ph.duration;
    x += v * d + ph.accel * d * d / 2 + ph.jerk * d * d * d / 6;
    v += ph.accel * d + ph.jerk * d * d / 2;
    t += d;
  }
  // The second half's breakpoints mirror the first half's exactly.
  for (size_t p = middle + 1; p <= n; ++p) start_tau[p] = 1 - start_tau[n - p];
  std::vector<ReferencePiece> pieces;
  for (size_t p = 0; p < n; ++p) {
    if (m.phases[p].duration == 0 || !(start_tau[p + 1] > start_tau[p])) continue;
    if (p <= middle) {
      const MotionPhase& ph = m.phases[p];
      pieces.push_back(PhasePiece(start_tau[p], start_tau[p + 1], start_tau[p], start_x[p],
                                  start_v[p], ph.accel, ph.jerk, m));
    } else {
      const size_t q = n - 1 - p;  // the mirrored phase; this piece ends where that one starts
      ReferencePiece piece = PhasePiece(start_tau[p], start_tau[p + 1], start_tau[p + 1], 0,
                                        start_v[q], -m.phases[q].accel, m.phases[q].jerk, m);
      piece.c[0] = 1 - start_x[q] / m.length;
      pieces.push_back(piece);
    }
  }
  return pieces;
}

}  // namespace

ProfileState EvaluateReferencePiece(const ReferencePiece& p, double tau) {
  ProfileState out;
  if (p.shape == ReferenceShape::kPolynomial) {
    const double d = tau - p.anchor;
    out.s = p.c[0] + d * (p.c[1] + d * (p.c[2] + d * p.c[3]));
    out.ds_dtau = p.c[1] + d * (2 * p.c[2] + d * 3 * p.c[3]);
    out.d2s_dtau2 = 2 * p.c[2] + 6 * p.c[3] * d;
    return out;
  }
  const double width = p.tau_end - p.tau_begin;
  const double angle = kHalfPi * (tau - p.tau_begin) / width;
  const double rate = kHalfPi / width;
  if (p.shape == ReferenceShape::kSineRise) {
    // cos as the sine of the complementary angle: exactly 0 at the piece's end.
    const double cosine = std::sin(kHalfPi * (p.tau_end - tau) / width);
    out.s = p.c[0] + p.c[1] * (1 - cosine);
    out.ds_dtau = p.c[1] * rate * std::sin(angle);
    out.d2s_dtau2 = p.c[1] * rate * rate * cosine;
  } else {
    out.s = p.c[0] - p.c[1] * (1 - std::sin(angle));
    out.ds_dtau = p.c[1] * rate * std::cos(angle);
    out.d2s_dtau2 = -p.c[1] * rate * rate * std::sin(angle);
  }
  return out;
}

Profile::Profile(ProfileType type, double duration_s, double min_duration_s, double length,
                 std::vector<ReferencePiece> pieces)
    : type_(type),
      duration_s_(duration_s),
      min_duration_s_(min_duration_s),
      length_(length),
      pieces_(std::move(pieces)) {}

Profile Profile::Constant(double duration_s) {
  RequireDuration(duration_s);
  return Profile(ProfileType::kConstant, duration_s, 0, 0, {Polynomial(0, 1, 0, 0, 1)});
}

Profile Profile::Ease(double k1, double k2, double duration_s) {
  RequireDuration(duration_s);
  RequireFractions(k1, k2, "k1", "k2");
  const double f = 2 * k1 / kPi + (k2 - k1) + 2 * (1 - k2) / kPi;
  const double rise = 2 * k1 / (kPi * f);        // s(k1)
  const double fall = 2 * (1 - k2) / (kPi * f);  // 1 - s(k2)
  std::vector<ReferencePiece> pieces;
  if (k1 > 0) pieces.push_back(Sine(ReferenceShape::kSineRise, 0, k1, 0, rise));
  if (k2 > k1) pieces.push_back(Polynomial(k1, k2, k1, rise, 1 / f));
  if (k2 < 1) pieces.push_back(Sine(ReferenceShape::kSineFall, k2, 1, 1, fall));
  return Profile(ProfileType::kEase, duration_s, 0, 0, std::move(pieces));
}

Profile Profile::Accel(double t1, double t2, double duration_s) {
  RequireDuration(duration_s);
  RequireFractions(t1, t2, "t1", "t2");
  const double v0 = 2 / (1 + t2 - t1);
  std::vector<ReferencePiece> pieces;
  if (t1 > 0) pieces.push_back(Polynomial(0, t1, 0, 0, 0, v0 / (2 * t1)));
  if (t2 > t1) pieces.push_back(Polynomial(t1, t2, t1, v0 * t1 / 2, v0));
  if (t2 < 1) pieces.push_back(Polynomial(t2, 1, 1, 1, 0, -v0 / (2 * (1 - t2))));
  return Profile(ProfileType::kAccel, duration_s, 0, 0, std::move(pieces));
}

Profile Profile::Table(const std::vector<TablePoint>& points_in, double duration_s,
                       const std::vector<size_t>& rest_points) {
  RequireDuration(duration_s);
  if (const auto problem = FindTableProblem(points_in)) {
    throw std::invalid_argument(problem->message);
  }
  // Knots on the 2^-30 grid of the core's tau: a steep piece's knot off the grid would move the
  // core's curve by its slope times half a step. kMinTableStep keeps the knots in order.
  std::vector<TablePoint> points = points_in;
  for (TablePoint& p : points) p.tau = std::round(p.tau * kTauGrid) / kTauGrid;
  const std::vector<double> m = FritschCarlsonSlopes(points, rest_points);
  std::vector<ReferencePiece> pieces;
  for (size_t k = 0; k + 1 < points.size(); ++k) {
    const double t0 = points[k].tau, t1 = points[k + 1].tau;
    const double h = t1 - t0;
    const double secant = (points[k + 1].s - points[k].s) / h;
    const double c3 = (m[k] + m[k + 1] - 2 * secant) / (h * h);
    if (k + 2 < points.size()) {
      pieces.push_back(
          Polynomial(t0, t1, t0, points[k].s, m[k], (3 * secant - 2 * m[k] - m[k + 1]) / h, c3));
    } else {
      // The last piece is anchored at tau = 1, where s = 1 exactly.
      pieces.push_back(Polynomial(t0, t1, t1, points[k + 1].s, m[k + 1],
                                  (m[k] + 2 * m[k + 1] - 3 * secant) / h, c3));
    }
  }
  return Profile(ProfileType::kTable, duration_s, 0, 0, std::move(pieces));
}

Profile Profile::Trapezoid(double length, double v_max, double a_max) {
  const LimitedMotion m = PlanTrapezoidMotion(length, v_max, a_max);
  if (m.duration == 0) {
    return Profile(ProfileType::kTrapezoid, 0, 0, length, {Polynomial(0, 1, 0, 0, 1)});
  }
  return Profile(ProfileType::kTrapezoid, m.duration, m.duration, length, MotionPieces(m));
}

Profile Profile::Scurve(double length, double v_max, double a_max, double j_max) {
  const LimitedMotion m = PlanScurveMotion(length, v_max, a_max, j_max);
  if (m.duration == 0) {
    return Profile(ProfileType::kScurve, 0, 0, length, {Polynomial(0, 1, 0, 0, 1)});
  }
  return Profile(ProfileType::kScurve, m.duration, m.duration, length, MotionPieces(m));
}

Profile Profile::Computed(std::vector<ReferencePiece> pieces, double duration_s, double length) {
  RequireDuration(duration_s);
  if (pieces.empty() || pieces.front().tau_begin != 0 || pieces.back().tau_end != 1) {
    throw std::invalid_argument("a computed profile's pieces must cover [0, 1]");
  }
  return Profile(ProfileType::kTable, duration_s, duration_s, length, std::move(pieces));
}

Profile Profile::WithDuration(double duration_s) const {
  RequireDuration(duration_s);
  if (duration_s < min_duration_s_) {
    throw std::invalid_argument("a " + std::string(ProfileTypeName(type_)) +
                                " profile cannot be shorter than its limits allow");
  }
  Profile out = *this;
  out.duration_s_ = duration_s;
  return out;
}

ProfileState Profile::Evaluate(double tau) const {
  tau = std::clamp(tau, 0.0, 1.0);
  // The last piece whose start is at or before tau.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), tau,
                             [](double t, const ReferencePiece& p) { return t < p.tau_begin; });
  const ReferencePiece& piece = it == pieces_.begin() ? pieces_.front() : *(it - 1);
  ProfileState out = EvaluateReferencePiece(piece, tau);
  // Normalized by definition: the pieces meet 0 and 1 to within an ulp or two (a sine amplitude
  // such as 2 k1 / (pi f) is rounded), and the ends are made exact.
  out.s = tau == 0 ? 0.0 : (tau == 1 ? 1.0 : std::clamp(out.s, 0.0, 1.0));
  return out;
}

}  // namespace glidepath::host
