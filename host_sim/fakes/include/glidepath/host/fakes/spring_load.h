// SpringLoad: a load on a spring riding on an axis's carriage (the mount's resonance), stepped
// exactly once per tick, so that the same carriage motion gives the same bits on every run.
#pragma once

#include <stdint.h>

namespace glidepath::host {

// The mode, in Hz and as a damping ratio.
struct ResonanceSettings {
  double freq_hz = 20.0;
  double damping = 0.1;  // zeta, in [0, 1)
};

// The range a mode may take at `tick_hz`: above kMinResonanceHz (a slower mode could not be
// watched ringing within kMaxResonanceSettleS), and at most MaxResonanceHz, the same ceiling of
// radians per tick as the simulated servo loop (kMaxServoSubsteps steps of 0.1 rad).
inline constexpr double kMinResonanceHz = 0.2;
inline constexpr double kMaxResonanceSettleS = 10.0;
double MaxResonanceHz(uint32_t tick_hz);

// How long the run keeps watching the load after the program's last tick (ticks): until the
// envelope exp(-zeta w t) has fallen to 5 %, at least 2 and at most 20 periods, and at most
// kMaxResonanceSettleS (the bound on what a finished run may still cost).
uint64_t ResonanceSettleTicks(const ResonanceSettings& settings, uint32_t tick_hz);

// Base excitation: the load y follows the carriage x through a spring and a damper,
//   y'' = w^2 (x - y) + 2 zeta w (x' - y'),  w = 2 pi freq_hz.
// The carriage moves in a straight line between the positions it reaches at the ends of the
// ticks (the fake servo's motor, the fake stepper's steps spread over their tick). Along such a
// line y = x solves the equation, so the deflection z = y - x rings freely within the tick,
// z'' + 2 zeta w z' + w^2 z = 0, and only z' jumps where the carriage's velocity changes. The
// free motion over one tick is the exact matrix exponential of the linear system, computed once
// by scaling and squaring a Taylor series (only +, -, *, /: the same bits on every IEEE machine).
class SpringLoad {
 public:
  // `settings` must be within the range above (asserted; the scenario reader refuses the rest).
  SpringLoad(const ResonanceSettings& settings, uint32_t tick_hz);

  // The load at rest on the carriage at `position` (power-up).
  void Reset(double position);

  // One tick: the carriage went in a straight line to `carriage_end`.
  void AdvanceTick(double carriage_end);

  double position() const { return carriage_ + z_; }   // the load, y
  double deflection() const { return z_; }             // y - x
  double deflection_rate() const { return w_ * zr_; }  // y' - x'
  const ResonanceSettings& settings() const { return settings_; }

 private:
  ResonanceSettings settings_;
  double tick_s_;
  double w_;
  double phi_[2][2];  // one tick of free motion of (z, z'/w)
  double carriage_ = 0.0;
  double carriage_velocity_ = 0.0;  // over the last tick
  double z_ = 0.0;
  double zr_ = 0.0;  // z' / w: keeps the state matrix's entries of the order of w h
};

}  // namespace glidepath::host
