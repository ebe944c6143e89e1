// Trapezoid and S-curve timing from path limits: every case in closed form, no iteration.
#include "glidepath/host/profiles/limited_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace glidepath::host {

namespace {

void RequirePositive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0)) {
    throw std::invalid_argument(std::string(name) + " must be finite and greater than 0");
  }
}

void RequireLength(double length) {
  if (!std::isfinite(length) || length < 0) {
    throw std::invalid_argument("the move length must be finite and not negative");
  }
}

}  // namespace

LimitedMotion PlanTrapezoidMotion(double length, double v_max, double a_max) {
  RequireLength(length);
  RequirePositive(v_max, "v_max");
  RequirePositive(a_max, "a_max");
  double accel_time = 0;
  double cruise_time = 0;
  double peak = 0;
  if (length >= v_max * v_max / a_max) {
    peak = v_max;
    accel_time = v_max / a_max;
    cruise_time = std::max(0.0, length / v_max - accel_time);
  } else {
    accel_time = std::sqrt(length / a_max);
    peak = std::min(v_max, a_max * accel_time);
  }
  LimitedMotion m;
  m.length = length;
  m.duration = 2 * accel_time + cruise_time;
  m.peak_velocity = peak;
  m.peak_acceleration = length > 0 ? a_max : 0;
  m.phases = {{accel_time, a_max, 0}, {cruise_time, 0, 0}, {accel_time, -a_max, 0}};
  return m;
}

LimitedMotion PlanScurveMotion(double length, double v_max, double a_max, double j_max) {
  RequireLength(length);
  RequirePositive(v_max, "v_max");
  RequirePositive(a_max, "a_max");
  RequirePositive(j_max, "j_max");
  double jerk_time = 0;   // each of the four jerk phases
  double const_time = 0;  // each of the two constant-acceleration phases
  double cruise_time = 0;
  double peak_v = 0;
  // Accelerating from rest to v_max: does the acceleration reach a_max on the way?
  if (v_max * j_max >= a_max * a_max) {
    jerk_time = a_max / j_max;
    const_time = std::max(0.0, v_max / a_max - jerk_time);
  } else {
    jerk_time = std::sqrt(v_max / j_max);
  }
  // Acceleration and deceleration cover v_max * (2 jerk_time + const_time) together.
  const double ramp_distance = v_max * (2 * jerk_time + const_time);
  if (length >= ramp_distance) {
    peak_v = v_max;
    cruise_time = std::max(0.0, (length - ramp_distance) / v_max);
  } else if (length >= 2 * a_max * a_max * a_max / (j_max * j_max)) {
    // v_max unreached, a_max reached: vp^2 + vp a^2/j - a L = 0, in the form without cancellation.
    const double b = a_max * a_max / j_max;
    peak_v = 2 * a_max * length / (b + std::sqrt(b * b + 4 * a_max * length));
    peak_v = std::min(peak_v, v_max);
    jerk_time = a_max / j_max;
    const_time = std::max(0.0, peak_v / a_max - jerk_time);
  } else {
    // Neither reached: L = 2 j Tj^3, vp = j Tj^2.
    jerk_time = std::cbrt(length / (2 * j_max));
    peak_v = std::min(v_max, j_max * jerk_time * jerk_time);
    const_time = 0;
  }
  const double peak_a = std::min(a_max, j_max * jerk_time);
  LimitedMotion m;
  m.length = length;
  m.duration = 4 * jerk_time + 2 * const_time + cruise_time;
  m.peak_velocity = peak_v;
  m.peak_acceleration = peak_a;
  m.phases = {{jerk_time, 0, j_max},      {const_time, peak_a, 0}, {jerk_time, peak_a, -j_max},
              {cruise_time, 0, 0},        {jerk_time, 0, -j_max},  {const_time, -peak_a, 0},
              {jerk_time, -peak_a, j_max}};
  return m;
}

}  // namespace glidepath::host
