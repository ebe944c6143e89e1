// ServoPlant: a drive's closed position loop as a second-order system with velocity and
// acceleration limits, integrated with fixed steps so that the same inputs give the same bits.
#pragma once

#include <stdint.h>

#include <limits>

namespace glidepath::host {

// The loop's settings, in counts and seconds. Unset limits are infinite.
struct ServoSettings {
  double natural_hz = 25.0;  // undamped natural frequency of the closed loop
  double damping = 0.7;      // damping ratio zeta
  double velocity_limit = std::numeric_limits<double>::infinity();      // counts/s
  double acceleration_limit = std::numeric_limits<double>::infinity();  // counts/s^2
  double following_error_limit = std::numeric_limits<double>::infinity();  // counts; the drive trips beyond it
};

// The most RK4 substeps one tick may take: the bound on the simulator's cost per axis and tick.
inline constexpr int kMaxServoSubsteps = 256;

// The loop's fastest rate (rad/s): the larger magnitude of the roots of s^2 + 2 zeta wn s + wn^2,
// wn for zeta <= 1 and wn (zeta + sqrt(zeta^2 - 1)) above. The integrator's step is set by it.
double ServoFastestRate(const ServoSettings& settings);
// Whether the settings can be integrated at `tick_hz` within kMaxServoSubsteps; if not,
// `*max_natural_hz` (when given) is the largest natural_hz that can at the same damping.
bool ServoIntegrable(const ServoSettings& settings, uint32_t tick_hz, double* max_natural_hz = nullptr);

// The motor follows a reference r(t) with velocity feed-forward:
//   x'' = clamp(wn^2 (r - x) + 2 zeta wn (r' - x'), +-acceleration_limit),
// and x' is held within +-velocity_limit. Integrated with classical Runge-Kutta (only +, -, *, /,
// so the result is the same on every IEEE machine), in enough substeps per tick that the fastest
// rate times h is <= 0.1 (well inside RK4's stable region, so no state ever grows to inf or NaN):
// settings that would need more than kMaxServoSubsteps are refused by their reader
// (ServoIntegrable), and asserted here.
class ServoPlant {
 public:
  ServoPlant(const ServoSettings& settings, uint32_t tick_hz);

  // Puts the motor at rest at `position` (power-up).
  void Reset(double position);

  // Advances one tick, following r(t) = reference + reference_velocity * t within it
  // (reference_velocity in counts/s).
  void AdvanceTick(double reference, double reference_velocity);

  double position() const { return x_; }
  double velocity() const { return v_; }
  double acceleration() const { return a_; }  // mean over the last tick
  uint64_t saturated_ticks() const { return saturated_ticks_; }  // ticks in which a limit acted
  int substeps() const { return substeps_; }

 private:
  double Acceleration(double x, double v, double r, double rv, bool* saturated) const;

  ServoSettings settings_;
  double tick_s_;
  double wn_;
  double h_;
  int substeps_;
  double x_ = 0.0;
  double v_ = 0.0;
  double a_ = 0.0;
  uint64_t saturated_ticks_ = 0;
};

// What the settings predict for the largest following error (setpoint - position, counts) when
// the setpoints come from a trajectory whose acceleration stays within `a` = peak_acceleration
// (counts/s^2), rounded to whole counts, with a velocity feed-forward, and no limit acts:
//   a H1  +  a dt (G1 + dt) / 2  +  a dt^2 (1 + TV) / 4  +  (1 + TV) / 2.
// - a H1: the continuous loop's lag; H1 = (1 + q) / ((1 - q) wn^2) is the L1 norm of the error's
//   impulse response 1 / (s^2 + 2 zeta wn s + wn^2).
// - the feed-forward's sampling: a feed-forward that is the tick's derivative rather than its
//   forward difference makes the extrapolated position fall short by up to a dt^2 / 2 per tick;
//   the loop's responses to those jumps sum to at most a dt (G1 + dt) / 2, with G1 the L1 norm
//   of its response to a unit position jump; and the piecewise-linear reference lies within
//   a dt^2 / 8 of the smooth one.
// - rounding: each tick's setpoint is off by at most half a count, and the jumps between ticks
//   excite the response to a unit jump, whose total variation is TV = (1 + q) / (1 - q).
// q = exp(-pi zeta / sqrt(1 - zeta^2)) is the overshoot ratio (0 for zeta >= 1);
// G1 = 1 / (zeta wn sqrt(1 - zeta^2)) for zeta < 1, 2 zeta / wn otherwise.
double PredictedMaxFollowingError(const ServoSettings& settings, uint32_t tick_hz,
                                  double peak_acceleration);

// The steady following error under a constant acceleration (counts): a / wn^2. A trajectory
// that holds `acceleration` for several loop time constants reaches close to it.
double SteadyFollowingError(const ServoSettings& settings, double acceleration);

}  // namespace glidepath::host
