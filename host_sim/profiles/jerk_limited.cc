// Jerk-limited motion along curved paths: the velocity/acceleration-optimal profile averaged over
// a sliding window (piecewise constant jerk), then stretched in time until every axis limit holds.
#include "glidepath/host/profiles/jerk_limited.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "glidepath/host/geometry/corners.h"

namespace glidepath::host {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Every limit is met with this factor on the samples (the plan's per-tick check allows 1e-9, the
// tests 1e-3): room for what happens between samples.
constexpr double kMargin = 0.998;
// The share of j_max the geometry's own jerk (|q'''| v^3) may take in the first step.
constexpr double kGeometryJerkShare = 0.9;
// The share of j_max a curvature step at a G1 join may take in the first step.
constexpr double kJoinShare = 0.8;
// Windows tried, as multiples of max_i a_max_i / j_max_i (the scurve's jerk time on one axis).
constexpr double kWindowFactors[] = {0.7, 1.0, 1.4, 2.0};
// Samples per profile over the whole move (at least two on every piece: both ends).
constexpr double kSamples = 20000;

// A G1 join where q'' steps: the axis acceleration steps by step_i v^2 as the motion passes.
struct CurvatureStep {
  std::size_t piece = 0;  // the join at the start of this piece
  double s = 0;
  Point step{};
  double v_cap = kInf;  // the first step's path-speed cap there
};

std::vector<CurvatureStep> CurvatureSteps(const Path& path, const ArcLengthTable& table, const PathLimits& limits) {
  const int axes = path.axis_count();
  double top2 = 0;  // the path speed squared no motion within v_max exceeds (|dq/ds| = 1)
  for (int i = 0; i < axes; ++i) top2 += limits.v_max[i] * limits.v_max[i];
  const double top = std::min(std::sqrt(top2), limits.v_path);
  std::vector<CurvatureStep> steps;
  for (std::size_t p = 0; p + 1 < path.piece_count(); ++p) {
    if (IsCorner(path, p)) continue;  // a stop
    const ArcDerivatives left = ArcDerivativesAt(path.piece(p), axes, 1.0);
    const ArcDerivatives right = ArcDerivativesAt(path.piece(p + 1), axes, 0.0);
    CurvatureStep c;
    c.piece = p + 1;
    c.s = table.PieceStart(p + 1);
    double x = kInf;
    for (int i = 0; i < axes; ++i) {
      c.step[i] = right.d2[i] - left.d2[i];
      const double size = std::fabs(c.step[i]);
      if (limits.j_max[i] > 0 && size > 0 && std::isfinite(size)) {
        x = std::min(x, kJoinShare * limits.j_max[i] * limits.tick_s / size);
      }
    }
    if (x == kInf) continue;
    c.v_cap = std::sqrt(x);
    if (c.v_cap >= top) continue;  // a rounding-sized step (a G2 join): no motion is that fast
    steps.push_back(c);
  }
  return steps;
}

// The first step's path-speed cap at arc length s, for a sliding window of `window` seconds.
class SpeedCap {
 public:
  SpeedCap(const Path& path, const ArcLengthTable& table, const PathLimits& limits,
           const std::vector<CurvatureStep>& steps, double window)
      : path_(path), table_(table), limits_(limits), window_(window) {
    double accel2 = 0;
    for (int i = 0; i < path.axis_count(); ++i) accel2 += limits.a_max[i] * limits.a_max[i];
    // The averaged speed through a V-shaped dip to v0 in a window centred on it is at most
    // v0 + A W / 4: a dip that deep where that leaves half the cap, else the cap held flat for
    // a window's travel on either side.
    const double lift = std::sqrt(accel2) * window_ / 4;
    for (const CurvatureStep& c : steps) {
      const bool dip = c.v_cap - lift >= 0.5 * c.v_cap;
      caps_.push_back({c.s, dip ? c.v_cap - lift : c.v_cap, dip ? 1e-9 * table.length() : c.v_cap * window_});
      reach_ = std::max(reach_, caps_.back().half_width);
    }
  }

  double operator()(double s) const { return std::min(GeometryCap(s), StepCap(s)); }

  // The cap where the geometry's own jerk (|q'''| v^3) binds, alone.
  double GeometryCap(double s) const {
    const int axes = path_.axis_count();
    const ChainParam at = table_.ParamAt(s);
    const ArcDerivatives g = ArcDerivativesAt(path_.piece(at.piece), axes, at.u);
    double v = kInf;
    for (int i = 0; i < axes; ++i) {
      const double d3 = std::fabs(g.d3[i]);
      if (limits_.j_max[i] > 0 && d3 > 0 && std::isfinite(d3)) v = std::min(v, std::cbrt(kGeometryJerkShare * limits_.j_max[i] / d3));
    }
    return v;
  }

 private:
  double StepCap(double s) const {
    double v = kInf;
    // Around a curvature step, so that the averaged motion passes it no faster than its cap.
    auto it = std::lower_bound(caps_.begin(), caps_.end(), s - reach_, [](const Cap& c, double at_s) { return c.s < at_s; });
    for (; it != caps_.end() && it->s <= s + reach_; ++it) {
      if (std::fabs(it->s - s) <= it->half_width) v = std::min(v, it->v);
    }
    return v;
  }

  const Path& path_;
  const ArcLengthTable& table_;
  const PathLimits& limits_;
  struct Cap {
    double s, v, half_width;
  };
  double window_;
  std::vector<Cap> caps_;
  double reach_ = 0;
};

// The path-speed cap the averaged motion needs from its base (step 1, beside SpeedCap's). A
// sharp dip of the maximum-velocity curve or of SpeedCap (a blend's middle) is held flat for
// half a window's travel on either side: the base then brakes and speeds up a window apart, so
// that the average's path jerk stays that of one of them, a / W, not 2 a / W. And toward any
// low speed the cap rises no faster than the path can brake (kRampShare of it), easing off as
// it nears the top speed (x = v^2 concave in s), so that the base rides it smoothly instead of
// braking at full rate into a wall: a straight run of x that the base's merge keeps as one piece
// is boxed at the wall's speed over all of it. Tabulated on samples of arc length (the least of
// the two samples around s between them).
class WindowCap {
 public:
  WindowCap(const Path& path, const ArcLengthTable& table, const PathLimits& free,
            const SpeedCap& cap, double window) {
    const int axes = path.axis_count();
    const double step = table.length() / kTableSamples;
    std::vector<double> raw;
    for (std::size_t p = 0; p < path.piece_count(); ++p) {
      const double length = table.PieceLength(p), start = table.PieceStart(p);
      const std::size_t n =
          std::max<std::size_t>(kLeastPerPiece, static_cast<std::size_t>(std::ceil(length / step)));
      for (std::size_t k = p == 0 ? 0 : 1; k <= n;
           ++k) {  // a join is the last sample of the piece before
        const double at_s = std::min(
            start + length * static_cast<double>(k) / static_cast<double>(n), table.length());
        const ChainParam at = table.ParamAt(at_s);
        const ArcDerivatives g = ArcDerivativesAt(path.piece(at.piece), axes, at.u);
        double slow = 0;  // 1 / the path's braking along the tangent
        for (int i = 0; i < axes; ++i) slow = std::max(slow, std::fabs(g.d1[i]) / free.a_max[i]);
        s_.push_back(at_s);
        const double curve = std::min(cap.GeometryCap(at_s), MaxPathSpeed(g.d1, g.d2, axes, free));
        raw.push_back(curve);
        v_.push_back(std::min(curve, cap(at_s)));
        braking_.push_back(kRampShare / slow);
      }
    }
    double top = 0;
    for (const double v : raw) {
      if (std::isfinite(v)) top = std::max(top, v);
    }
    for (std::size_t j = 0; j < s_.size(); ++j) HoldSharpDip(raw, j, window);
    for (std::size_t k = 1; k < s_.size(); ++k) Ramp(k - 1, k, top);
    for (std::size_t k = s_.size() - 1; k-- > 0;) Ramp(k + 1, k, top);
  }

  double operator()(double s) const {
    auto it = std::lower_bound(s_.begin(), s_.end(), s);
    if (it == s_.end()) return v_.back();
    const std::size_t k = static_cast<std::size_t>(it - s_.begin());
    return k == 0 ? v_[0] : std::min(v_[k - 1], v_[k]);
  }

 private:
  static constexpr double kTableSamples = 16384;
  static constexpr std::size_t kLeastPerPiece = 16;
  static constexpr double kRampShare = 0.97;
  static constexpr double kEase =
      0.15;  // the ramp rises at (1 - kEase) of its rate at the top speed
  static constexpr double kSharpRise =
      1.25;  // a dip is sharp where the cap rises this much within its hold

  // Range [first, last) of the samples within `reach` of sample j.
  std::pair<std::size_t, std::size_t> Around(std::size_t j, double reach) const {
    const auto lo = std::lower_bound(s_.begin(), s_.end(), s_[j] - reach);
    const auto hi = std::upper_bound(s_.begin(), s_.end(), s_[j] + reach);
    return {static_cast<std::size_t>(lo - s_.begin()), static_cast<std::size_t>(hi - s_.begin())};
  }

  void HoldSharpDip(const std::vector<double>& raw, std::size_t j, double window) {
    const double v = raw[j];
    if (!std::isfinite(v)) return;
    const bool minimum = (j == 0 || v < raw[j - 1]) && (j + 1 == raw.size() || v <= raw[j + 1]);
    if (!minimum) return;
    const auto [first, last] = Around(j, 0.5 * v * window);
    if (!(std::max(raw[first], raw[last - 1]) > kSharpRise * v)) return;
    for (std::size_t k = first; k < last; ++k) v_[k] = std::min(v_[k], v);
  }

  // Sample `to` no faster than the ramp from its neighbour `from` allows.
  void Ramp(std::size_t from, std::size_t to, double top) {
    const double x = v_[from] * v_[from];
    if (!(x < top * top)) return;
    const double rise =
        2 * braking_[to] * std::fabs(s_[to] - s_[from]) * (1 - kEase * x / (top * top));
    v_[to] = std::min(v_[to], std::sqrt(x + rise));
  }

  std::vector<double> s_, v_, braking_;
};

// A stretch of constant jerk in physical time, its Taylor coefficients at t0.
struct TimePiece {
  double t0 = 0, t1 = 0;
  double s = 0, v = 0, a = 0, j = 0;
};

std::vector<TimePiece> TimePieces(const Profile& profile, double length) {
  const double T = profile.duration_s();
  std::vector<TimePiece> out;
  for (const ReferencePiece& piece : profile.pieces()) {
    if (!(piece.tau_end > piece.tau_begin)) continue;
    const ProfileState st = EvaluateReferencePiece(piece, piece.tau_begin);
    out.push_back({piece.tau_begin * T, piece.tau_end * T, st.s * length, st.ds_dtau * length / T,
                   st.d2s_dtau2 * length / (T * T), 0});
  }
  return out;
}

// One rest-to-rest stretch of quadratic pieces (times from its start, 0 to D), held at its end
// positions outside, with the integral of s for the sliding average.
class Stretch {
 public:
  Stretch(std::vector<TimePiece> pieces, double end_s) : pieces_(std::move(pieces)), end_s_(end_s) {
    const double t0 = pieces_.front().t0;
    prefix_.push_back(0);
    for (TimePiece& p : pieces_) {
      p.t0 -= t0;
      p.t1 -= t0;
      const double h = p.t1 - p.t0;
      prefix_.push_back(prefix_.back() + p.s * h + p.v * h * h / 2 + p.a * h * h * h / 6);
    }
    duration_ = pieces_.back().t1;
  }
  double duration() const { return duration_; }
  std::vector<double> Breaks() const {
    std::vector<double> b;
    for (const TimePiece& p : pieces_) b.push_back(p.t0);
    b.push_back(duration_);
    return b;
  }

  struct State {
    double integral, s, v, a;
  };
  // At time t, by the closed form of the piece that holds `probe` (one-sided at breakpoints).
  State At(double t, double probe) const {
    if (probe < 0) return {pieces_.front().s * t, pieces_.front().s, 0, 0};
    if (probe >= duration_) return {prefix_.back() + end_s_ * (t - duration_), end_s_, 0, 0};
    auto it = std::upper_bound(pieces_.begin(), pieces_.end(), probe, [](double x, const TimePiece& p) { return x < p.t0; });
    const std::size_t k = static_cast<std::size_t>(it - pieces_.begin()) - 1;
    const TimePiece& p = pieces_[k];
    const double h = t - p.t0;
    return {prefix_[k] + p.s * h + p.v * h * h / 2 + p.a * h * h * h / 6, p.s + p.v * h + p.a * h * h / 2, p.v + p.a * h, p.a};
  }

 private:
  std::vector<TimePiece> pieces_;
  std::vector<double> prefix_;
  double end_s_;
  double duration_ = 0;
};

// The sliding average of one stretch over `window`, as constant-jerk pieces starting at `offset`.
void AverageStretch(const Stretch& stretch, double window, double offset, std::vector<TimePiece>* out) {
  std::vector<double> breaks = stretch.Breaks();
  const std::size_t n = breaks.size();
  for (std::size_t k = 0; k < n; ++k) breaks.push_back(breaks[k] + window);
  std::sort(breaks.begin(), breaks.end());
  const double end = stretch.duration() + window;
  const double tiny = 1e-12 * end;
  std::vector<double> cuts;
  for (const double b : breaks) {
    if (cuts.empty() || b - cuts.back() > tiny) cuts.push_back(b);
  }
  cuts.back() = end;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double b = cuts[k], mid = 0.5 * (cuts[k] + cuts[k + 1]);
    const Stretch::State now = stretch.At(b, mid), before = stretch.At(b - window, mid - window);
    TimePiece p;
    p.t0 = offset + b;
    p.t1 = offset + cuts[k + 1];
    p.s = (now.integral - before.integral) / window;
    p.v = (now.s - before.s) / window;
    p.a = (now.v - before.v) / window;
    p.j = (now.a - before.a) / window;
    out->push_back(p);
  }
}

// The velocity/acceleration-optimal profile averaged stretch by stretch (split at its stops).
std::vector<TimePiece> AverageProfile(const Profile& base, double length, double window) {
  const std::vector<TimePiece> pieces = TimePieces(base, length);
  double peak = 0;
  for (const TimePiece& p : pieces) peak = std::max(peak, p.v + std::max(0.0, p.a) * (p.t1 - p.t0));
  std::vector<TimePiece> out;
  double offset = 0;
  std::size_t first = 0;
  for (std::size_t k = 1; k <= pieces.size(); ++k) {
    const bool stop = k == pieces.size() || pieces[k].v <= 1e-9 * peak;
    if (!stop) continue;
    const double end_s = k == pieces.size() ? length : pieces[k].s;
    const Stretch stretch(std::vector<TimePiece>(pieces.begin() + static_cast<std::ptrdiff_t>(first),
                                                 pieces.begin() + static_cast<std::ptrdiff_t>(k)),
                          end_s);
    AverageStretch(stretch, window, offset, &out);
    offset += stretch.duration() + window;
    first = k;
  }
  return out;
}

// Normalized for Profile::Computed (the last piece anchored at tau = 1, where s = 1 exactly).
Profile ToProfile(const std::vector<TimePiece>& pieces, double length) {
  const double T = pieces.back().t1;
  std::vector<ReferencePiece> out;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const TimePiece& p = pieces[k];
    const bool last = k + 1 == pieces.size();
    double s = p.s, v = p.v, a = p.a;
    if (last) {  // the Taylor coefficients at the end
      const double h = p.t1 - p.t0;
      s = length;
      v = p.v + p.a * h + p.j * h * h / 2;
      a = p.a + p.j * h;
    }
    ReferencePiece r;
    r.tau_begin = k == 0 ? 0.0 : p.t0 / T;
    r.tau_end = last ? 1.0 : p.t1 / T;
    r.shape = ReferenceShape::kPolynomial;
    r.anchor = last ? 1.0 : r.tau_begin;
    r.c[0] = last ? 1.0 : s / length;
    r.c[1] = v * T / length;
    r.c[2] = a * T * T / (2 * length);
    r.c[3] = p.j * T * T * T / (6 * length);
    out.push_back(r);
  }
  return Profile::Computed(std::move(out), T, length);
}

// The axis jerk, acceleration and velocity at one place and path motion (s', s'', s''').
void AxisMotion(const ArcDerivatives& g, int axes, double v, double a, double j, Point* vel, Point* acc, Point* jerk) {
  for (int i = 0; i < axes; ++i) {
    (*vel)[i] = g.d1[i] * v;
    (*acc)[i] = g.d2[i] * v * v + g.d1[i] * a;
    (*jerk)[i] = g.d3[i] * v * v * v + 3 * g.d2[i] * v * a + g.d1[i] * j;
  }
}

struct PathMotion {
  double s = 0, v = 0, a = 0, j = 0;
};

PathMotion MotionAt(const ReferencePiece& piece, double tau, double T, double length) {
  const ProfileState st = EvaluateReferencePiece(piece, tau);
  return {st.s * length, st.ds_dtau * length / T, st.d2s_dtau2 * length / (T * T), 6 * piece.c[3] * length / (T * T * T)};
}

// The smallest r with a / r^2 + b / r^3 <= 1 (r >= 1).
double StretchFor(double a, double b) {
  if (a + b <= 1) return 1;
  double lo = 1, hi = 2;
  while (a / (hi * hi) + b / (hi * hi * hi) > 1) hi *= 2;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (a / (mid * mid) + b / (mid * mid * mid) > 1 ? lo : hi) = mid;
  }
  return hi;
}

// The tau at which the profile reaches arc length s (bisection; the profile is non-decreasing).
double TauAt(const Profile& profile, double s_normalized) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (profile.Evaluate(mid).s < s_normalized ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

class LimitCheck {
 public:
  LimitCheck(const Path& path, const ArcLengthTable& table, const PathLimits& limits, const std::vector<CurvatureStep>& steps)
      : path_(path), table_(table), limits_(limits), steps_(steps), axes_(path.axis_count()) {}

  // The least time stretch r >= 1 under which every sample and every curvature step keeps
  // every axis within its limits, with kMargin.
  double RequiredStretch(const Profile& profile) const {
    const double T = profile.duration_s(), L = table_.length();
    double r = 1;
    for (const ReferencePiece& piece : profile.pieces()) {
      const double width = piece.tau_end - piece.tau_begin;
      const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(width * kSamples)));
      for (std::size_t k = 0; k <= n; ++k) {
        const PathMotion m = MotionAt(piece, piece.tau_begin + width * static_cast<double>(k) / static_cast<double>(n), T, L);
        r = std::max(r, StretchAt(m));
      }
    }
    for (const CurvatureStep& c : steps_) r = std::max(r, StepStretch(profile, c));
    return r;
  }

 private:
  // The stretch one sample needs.
  double StretchAt(const PathMotion& m) const {
    const ChainParam at = table_.ParamAt(std::clamp(m.s, 0.0, table_.length()));
    const ArcDerivatives g = ArcDerivativesAt(path_.piece(at.piece), axes_, at.u);
    Point vel{}, acc{}, jerk{};
    AxisMotion(g, axes_, m.v, m.a, m.j, &vel, &acc, &jerk);
    double r = 1;
    for (int i = 0; i < axes_; ++i) {
      if (!std::isfinite(vel[i] + acc[i] + jerk[i])) continue;  // a cusp, where the motion stops
      r = std::max(r, std::fabs(vel[i]) / (kMargin * limits_.v_max[i]));
      r = std::max(r, std::sqrt(std::fabs(acc[i]) / (kMargin * limits_.a_max[i])));
      if (limits_.j_max[i] > 0) r = std::max(r, std::cbrt(std::fabs(jerk[i]) / (kMargin * limits_.j_max[i])));
    }
    return r;
  }

  // At a G1 join: the acceleration steps by step_i v^2 within one tick, on top of the jerk of the
  // ticks around it (both sides' geometry, a tick before and after).
  double StepStretch(const Profile& profile, const CurvatureStep& c) const {
    const double T = profile.duration_s(), L = table_.length();
    const double tau = TauAt(profile, c.s / L);
    const double v = profile.Evaluate(tau).ds_dtau * L / T;
    double r = 1;
    for (int i = 0; i < axes_; ++i) {
      if (!(limits_.j_max[i] > 0)) continue;
      double jerk = 0;
      for (const double dt : {-limits_.tick_s, 0.0, limits_.tick_s}) {
        const double t = std::clamp(tau + dt / T, 0.0, 1.0);
        const auto& pieces = profile.pieces();
        auto it = std::upper_bound(pieces.begin(), pieces.end(), t, [](double x, const ReferencePiece& p) { return x < p.tau_begin; });
        const ReferencePiece& piece = it == pieces.begin() ? pieces.front() : *(it - 1);
        const PathMotion m = MotionAt(piece, t, T, L);
        for (const bool after : {false, true}) {
          const ArcDerivatives g = ArcDerivativesAt(path_.piece(after ? c.piece : c.piece - 1), axes_, after ? 0.0 : 1.0);
          Point vel{}, acc{}, j{};
          AxisMotion(g, axes_, m.v, m.a, m.j, &vel, &acc, &j);
          if (std::isfinite(j[i])) jerk = std::max(jerk, std::fabs(j[i]));
        }
      }
      const double limit = kMargin * limits_.j_max[i];
      r = std::max(r, StretchFor(std::fabs(c.step[i]) * v * v / limits_.tick_s / limit, jerk / limit));
    }
    return r;
  }

  const Path& path_;
  const ArcLengthTable& table_;
  const PathLimits& limits_;
  const std::vector<CurvatureStep>& steps_;
  int axes_;
};

// The plot's speed curve: the base plan's maximum-velocity curve, the profile's speed at each s.
std::vector<SpeedCurvePoint> Curve(std::vector<SpeedCurvePoint> base, const Profile& profile, double length) {
  for (SpeedCurvePoint& p : base) {
    const double tau = TauAt(profile, std::clamp(p.s / length, 0.0, 1.0));
    p.v = profile.Evaluate(tau).ds_dtau * length / profile.duration_s();
  }
  return base;
}

}  // namespace

ArcDerivatives ArcDerivativesAt(const CubicPiece& piece, int axes, double u) {
  const Point d1 = PieceDerivative(piece, axes, u), d2 = PieceSecondDerivative(piece, axes, u);
  Point d3{};
  for (int i = 0; i < axes; ++i) d3[i] = 6 * piece.a[i];
  const double speed2 = Dot(d1, d1, axes), speed = std::sqrt(speed2);
  const double d12 = Dot(d1, d2, axes);
  // u(s) and its derivatives: u' = 1/|C'|, u'' = -(C'.C'')/|C'|^4, and u''' from those.
  const double u1 = 1 / speed;
  const double u2 = -d12 / (speed2 * speed2);
  const double u3 = -(Dot(d2, d2, axes) + Dot(d1, d3, axes)) / (speed2 * speed2 * speed) +
                    4 * d12 * d12 / (speed2 * speed2 * speed2 * speed);
  ArcDerivatives out;
  for (int i = 0; i < axes; ++i) {
    out.d1[i] = d1[i] * u1;
    out.d2[i] = d2[i] * u1 * u1 + d1[i] * u2;
    out.d3[i] = d3[i] * u1 * u1 * u1 + 3 * d2[i] * u1 * u2 + d1[i] * u3;
  }
  return out;
}

TimeOptimalPlan PlanJerkLimited(const Path& path, const ArcLengthTable& table, const PathLimits& limits,
                                const TimeOptimalOptions& given) {
  // The speed caps are sampled on the grid: the finer first grid the caps were measured with
  // (0.02 rad a interval left the hairpin 7 points slower).
  TimeOptimalOptions options = given;
  options.max_turn_per_interval = std::min(options.max_turn_per_interval, 0.01);
  if (!(limits.tick_s > 0 && std::isfinite(limits.tick_s))) throw std::invalid_argument("a jerk-limited profile needs the tick period");
  const int axes = path.axis_count();
  double jerk_time = 0;
  for (int i = 0; i < axes; ++i) {
    if (limits.j_max[i] > 0) jerk_time = std::max(jerk_time, limits.a_max[i] / limits.j_max[i]);
  }
  if (!(jerk_time > 0 && std::isfinite(jerk_time))) throw std::invalid_argument("j_max must be finite and greater than 0");
  const double length = table.length();
  const std::vector<CurvatureStep> steps = CurvatureSteps(path, table, limits);
  const LimitCheck check(path, table, limits, steps);
  PathLimits free = limits;
  for (int i = 0; i < axes; ++i) free.j_max[i] = 0;
  const double jerk_free = PlanTimeOptimal(path, table, free, options).duration_s;
  double best_duration = kInf;
  TimeOptimalPlan best{Profile::Constant(1)};
  for (const double factor : kWindowFactors) {
    const double window = factor * jerk_time;
    const SpeedCap cap(path, table, limits, steps, window);
    const WindowCap held(path, table, free, cap, window);
    // With the window's cap and with SpeedCap's alone: the held dips and the ramps win on
    // blends and hairpins, and lose a little where SpeedCap's caps at the curvature steps bind
    // (the spiral) and on small blends (0.05 mm on the zigzag); the faster is kept.
    for (const bool hold : {true, false}) {
      PathLimits capped = free;
      capped.speed_cap = [&](double s) { return hold ? std::min(cap(s), held(s)) : cap(s); };
      TimeOptimalPlan base = PlanTimeOptimal(path, table, capped, options);
      const Profile averaged = ToProfile(AverageProfile(base.profile, length, window), length);
      const double duration = averaged.duration_s() * check.RequiredStretch(averaged);
      if (!(duration < best_duration)) continue;
      best_duration = duration;
      best = TimeOptimalPlan{averaged.WithDuration(duration)};
      best.grid_change = base.grid_change;
      best.grid_intervals = base.grid_intervals;
      best.curve = std::move(base.curve);
    }
  }
  best.duration_s = best.grid_duration_s = best_duration;
  best.jerk_free_duration_s = jerk_free;
  best.curve = Curve(std::move(best.curve), best.profile, length);
  return best;
}

}  // namespace glidepath::host
