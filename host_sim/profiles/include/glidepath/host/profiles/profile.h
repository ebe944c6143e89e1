// Profile: the double-precision reference distance-time function s(tau) of one move.
#pragma once

#include <vector>

#include "glidepath/host/profiles/profile_spec.h"

namespace glidepath::host {

// s and its first two derivatives with respect to normalized time tau.
struct ProfileState {
  double s = 0;
  double ds_dtau = 0;
  double d2s_dtau2 = 0;
};

// How a reference piece maps tau to s (x = (tau - tau_begin) / (tau_end - tau_begin)).
enum class ReferenceShape {
  kPolynomial,  // s = sum c[i] (tau - anchor)^i, c the Taylor coefficients at `anchor`
  kSineRise,    // s = c[0] + c[1] (1 - cos(pi x / 2)); c[0] is s at tau_begin (speed rises)
  kSineFall,    // s = c[0] - c[1] (1 - sin(pi x / 2)); c[0] is s at tau_end (speed falls)
};

// One closed-form piece of a profile on [tau_begin, tau_end].
struct ReferencePiece {
  double tau_begin = 0;
  double tau_end = 0;
  ReferenceShape shape = ReferenceShape::kPolynomial;
  double anchor = 0;  // kPolynomial only: tau_begin or tau_end, whichever keeps the end exact
  double c[4] = {0, 0, 0, 0};
};

// One piece's s and derivatives at tau (its closed form, also outside its own interval): what
// Profile::Evaluate uses, and how tests take one-sided limits at breakpoints.
ProfileState EvaluateReferencePiece(const ReferencePiece& piece, double tau);

// A normalized profile (s(0) = 0, s(1) = 1, non-decreasing, continuous) with its duration.
// Built by the factories below, which throw std::invalid_argument for parameters outside their
// documented domain (ParseProfile refuses those first, with the scenario's pointer).
class Profile {
 public:
  // s = tau.
  static Profile Constant(double duration_s);
  // Sinusoidal ease-in on [0, k1], constant speed 1/f, sinusoidal ease-out on [k2, 1], with
  // f = 2 k1 / pi + (k2 - k1) + 2 (1 - k2) / pi; 0 <= k1 <= k2 <= 1.
  static Profile Ease(double k1, double k2, double duration_s);
  // Constant acceleration on [0, t1], speed v0 = 2 / (1 + t2 - t1), constant deceleration on
  // [t2, 1]; 0 <= t1 <= t2 <= 1.
  static Profile Accel(double t1, double t2, double duration_s);
  // The monotone cubic (Fritsch-Carlson) through the points, whose tau are first rounded to the
  // core's 2^-30 grid (by at most 2^-31); FindTableProblem must find no problem with them. The
  // points indexed by `rest_points` get ds/dtau = 0 (FritschCarlsonSlopes).
  static Profile Table(const std::vector<TablePoint>& points, double duration_s,
                       const std::vector<size_t>& rest_points = {});
  // The shortest rest-to-rest move of `length` path units with |v| <= v_max and |a| <= a_max
  // (a triangle when short); its duration follows. length >= 0 (0 gives duration 0).
  static Profile Trapezoid(double length, double v_max, double a_max);
  // The shortest jerk-limited rest-to-rest move (seven phases, some of length zero when a limit
  // is never reached) with |v| <= v_max, |a| <= a_max, |jerk| <= j_max.
  static Profile Scurve(double length, double v_max, double a_max, double j_max);

  // A computed profile (PlanTimeOptimal's): polynomial pieces covering [0, 1] in order, with
  // s(0) = 0, s(1) = 1, continuous and non-decreasing, lasting duration_s, which is also its
  // shortest. The core runs it as a table of cubics (type kTable).
  static Profile Computed(std::vector<ReferencePiece> pieces, double duration_s, double length);

  // The same s(tau) lasting duration_s (> 0) instead: this is what `"fit": true` stretches.
  // For trapezoid and scurve, duration_s must be at least min_duration_s(); stretching time
  // uniformly scales velocity by T_min / T, acceleration by its square and jerk by its cube, so
  // every limit keeps holding, and the axis velocities and accelerations of any path fall
  // monotonically with T (which makes "the shortest duration that fits" a closed form).
  Profile WithDuration(double duration_s) const;

  ProfileType type() const { return type_; }
  double duration_s() const { return duration_s_; }
  // The shortest duration this profile may have: the limit-optimal one for trapezoid and
  // scurve, 0 for the others.
  double min_duration_s() const { return min_duration_s_; }
  // The move length the limits were solved for (trapezoid and scurve; 0 for the others).
  double length() const { return length_; }

  // s, ds/dtau and d2s/dtau2 at tau (clamped to [0, 1]); s(0) = 0 and s(1) = 1 exactly. At a
  // breakpoint the piece starting there is used. d2s/dtau2 may jump at breakpoints (accel, table,
  // trapezoid); ds/dtau is continuous inside, but a profile may start or end at non-zero speed
  // (accel with t1 = 0 or t2 = 1, ease with k1 = 0 or k2 = 1).
  ProfileState Evaluate(double tau) const;

  // The closed-form pieces, in tau order, covering [0, 1] without gaps: the encoder's input.
  const std::vector<ReferencePiece>& pieces() const { return pieces_; }

 private:
  Profile(ProfileType type, double duration_s, double min_duration_s, double length,
          std::vector<ReferencePiece> pieces);

  ProfileType type_;
  double duration_s_;
  double min_duration_s_;
  double length_;
  std::vector<ReferencePiece> pieces_;
};

}  // namespace glidepath::host
