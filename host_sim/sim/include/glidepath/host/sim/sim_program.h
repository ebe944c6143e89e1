// SimProgram: what the simulation needs to know about the program besides its setpoints.
#pragma once

#include <stdint.h>

#include <optional>
#include <string>
#include <vector>

#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host {

struct SimAxis {
  std::string name;
  std::string unit;
  double counts_per_unit = 1.0;
  std::optional<double> v_max;  // units/s
  std::optional<double> a_max;  // units/s^2
};

// One move's place on the program's ticks (issue 6's timing): the move runs from start_tick to
// end_tick, its dwell holds until dwell_end_tick (== end_tick without a dwell). For sources that
// are given a program as samples (SampledSource); the plan's runtime knows its own.
struct SimMove {
  uint64_t start_tick = 0;
  uint64_t end_tick = 0;
  uint64_t dwell_end_tick = 0;
  double trigger_pulse_s = 0.0;  // a camera-trigger pulse of this length at the dwell's start; 0: none
};

// The planned path speed at one instant beside the maximum-velocity curve there (the speed the
// limits alone would allow), for plot.svg's speed panel.
struct PathSpeedPoint {
  double t_s = 0;
  double v = 0;
  double v_limit = 0;
};

struct SimProgram {
  uint32_t tick_hz = 1000;
  std::vector<SimAxis> axes;
  uint64_t program_ticks = 0;  // last tick + 1
  std::vector<PathSpeedPoint> path_speed;  // the "optimal" moves' (empty when there are none)

  double duration_s() const {
    return program_ticks == 0 ? 0.0 : static_cast<double>(program_ticks - 1) / tick_hz;
  }
  // The index of the axis named `name`, or -1.
  int AxisIndex(const std::string& name) const;
};

// The scenario's axes as the simulation sees them.
std::vector<SimAxis> SimAxesOf(const Scenario& scenario);

}  // namespace glidepath::host
