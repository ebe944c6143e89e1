// SyntheticProgram: move-dwell programs sampled per tick, for the sim's tests until the plan's
// stream lands: minimum-jerk moves between targets, on issue 6's tick timing.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "glidepath/host/sim/sampled_source.h"
#include "glidepath/host/sim/sim_program.h"

namespace glidepath::host::synthetic {

struct SyntheticMove {
  std::vector<double> target;  // units, per axis
  double duration_s = 1.0;
  double dwell_s = 0.0;
  double trigger_pulse_s = 0.0;
};

struct Synthetic {
  SimProgram program;
  std::vector<double> samples;            // counts, tick-major
  std::vector<double> peak_acceleration;  // counts/s^2 per axis
  std::vector<double> peak_velocity;      // counts/s per axis
  std::vector<SimMove> moves;

  std::unique_ptr<SampledSource> Source(uint64_t lookahead_ticks = 50) const {
    std::vector<double> stop;
    for (const SimAxis& a : program.axes) stop.push_back(*a.a_max * a.counts_per_unit);
    return std::make_unique<SampledSource>(program.axes.size(), samples, program.tick_hz, stop,
                                           lookahead_ticks, moves);
  }
};

// x(tau) = x0 + (x1 - x0)(10 tau^3 - 15 tau^4 + 6 tau^5): peak speed 1.875 d/T, peak
// acceleration 10/sqrt(3) d/T^2.
inline Synthetic MakeSynthetic(std::vector<SimAxis> axes, std::vector<double> start,
                               const std::vector<SyntheticMove>& moves, uint32_t tick_hz) {
  Synthetic s;
  s.program.tick_hz = tick_hz;
  s.program.axes = std::move(axes);
  const size_t n = s.program.axes.size();
  s.peak_acceleration.assign(n, 0.0);
  s.peak_velocity.assign(n, 0.0);
  std::vector<double> at = start;
  for (size_t i = 0; i < n; ++i) s.samples.push_back(at[i] * s.program.axes[i].counts_per_unit);
  uint64_t tick = 0;
  for (const SyntheticMove& m : moves) {
    const uint64_t k = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(m.duration_s * tick_hz)));
    const uint64_t d = static_cast<uint64_t>(std::llround(m.dwell_s * tick_hz));
    const double T = static_cast<double>(k) / tick_hz;
    for (uint64_t j = 1; j <= k; ++j) {
      const double tau = static_cast<double>(j) / k;
      const double blend = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
      for (size_t i = 0; i < n; ++i) {
        s.samples.push_back((at[i] + (m.target[i] - at[i]) * blend) * s.program.axes[i].counts_per_unit);
      }
    }
    for (uint64_t j = 1; j <= d; ++j) {
      for (size_t i = 0; i < n; ++i) s.samples.push_back(m.target[i] * s.program.axes[i].counts_per_unit);
    }
    for (size_t i = 0; i < n; ++i) {
      const double delta = std::fabs(m.target[i] - at[i]) * s.program.axes[i].counts_per_unit;
      s.peak_acceleration[i] = std::max(s.peak_acceleration[i], 10.0 / std::sqrt(3.0) * delta / (T * T));
      s.peak_velocity[i] = std::max(s.peak_velocity[i], 1.875 * delta / T);
    }
    SimMove move;
    move.start_tick = tick;
    move.end_tick = tick + k;
    move.dwell_end_tick = tick + k + d;
    move.trigger_pulse_s = m.trigger_pulse_s;
    s.moves.push_back(move);
    tick += k + d;
    at = m.target;
  }
  s.program.program_ticks = tick + 1;
  return s;
}

// A camera slider: slide (mm, 80 counts/mm), pan and tilt (deg, 100 counts/deg); three moves
// with dwells and a trigger pulse at each stop.
inline Synthetic CameraSlider(uint32_t tick_hz = 1000) {
  std::vector<SimAxis> axes(3);
  axes[0] = SimAxis{"slide", "mm", 80.0, 250.0, 1500.0};
  axes[1] = SimAxis{"pan", "deg", 100.0, 90.0, 400.0};
  axes[2] = SimAxis{"tilt", "deg", 100.0, 60.0, 300.0};
  std::vector<SyntheticMove> moves = {
      {{300.0, 30.0, -5.0}, 2.5, 0.5, 0.05},
      {{600.0, 60.0, 5.0}, 2.5, 0.5, 0.05},
      {{900.0, 90.0, 0.0}, 2.5, 0.5, 0.05},
  };
  return MakeSynthetic(axes, {0.0, 0.0, 0.0}, moves, tick_hz);
}

}  // namespace glidepath::host::synthetic
