// The limit-optimal rest-to-rest moves behind the trapezoid and scurve profiles, in closed form.
#pragma once

#include <vector>

namespace glidepath::host {

// A stretch of constant jerk; `accel` is the acceleration at its start (a trapezoid's jumps).
struct MotionPhase {
  double duration = 0;  // s
  double accel = 0;     // units/s^2
  double jerk = 0;      // units/s^3
};

// A rest-to-rest move along the path: accelerating phases, one cruise, and their mirror image.
struct LimitedMotion {
  double length = 0;             // units
  double duration = 0;           // s
  double peak_velocity = 0;      // units/s
  double peak_acceleration = 0;  // units/s^2
  // An odd number of phases, symmetric about the middle one (the cruise); some may last 0.
  std::vector<MotionPhase> phases;
};

// Trapezoid: accelerate at a_max to v_max, cruise, decelerate; when length < v_max^2 / a_max,
// the triangle that peaks at sqrt(a_max * length). Duration L / v + v / a, or 2 sqrt(L / a).
// Throws std::invalid_argument unless length >= 0 and the limits are finite and > 0.
LimitedMotion PlanTrapezoidMotion(double length, double v_max, double a_max);

// Seven phases: jerk +j, constant a, jerk -j, cruise, jerk -j, constant -a, jerk +j. Where a
// limit is never reached the closed forms are: a_max unreached when accelerating to the peak
// speed vp takes less than 2 a/j of jerk (vp < a^2 / j); v_max unreached when length < v_max *
// (acceleration time); then vp solves vp^2 + vp a^2/j - a L = 0 (a_max reached, L >= 2 a^3/j^2)
// or L = 2 j Tj^3 with vp = j Tj^2 (neither reached). The time-optimal rest-to-rest solution.
// Throws std::invalid_argument unless length >= 0 and the limits are finite and > 0.
LimitedMotion PlanScurveMotion(double length, double v_max, double a_max, double j_max);

}  // namespace glidepath::host
