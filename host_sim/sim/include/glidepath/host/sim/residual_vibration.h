// ResidualVibrationMeter: how much each axis's load still rings after each move, from the trace.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <optional>
#include <vector>

#include "glidepath/host/sim/simulation.h"
#include "glidepath/host/sim/trace.h"

namespace glidepath::host {

// For every axis whose rows carry a load (TraceAxis::has_load): per planned move, the largest
// |load - motor| (counts, at the ticks' instants) over the move's dwell, from the tick at which
// its setpoint last changed, that is, once the setpoint has settled after the move's end and
// until the next move starts. A move without a dwell has no such tick (nullopt) unless it is
// the last: Finish adds what the rig watched after the program.
class ResidualVibrationMeter final : public TraceSink {
 public:
  explicit ResidualVibrationMeter(size_t axis_count) : axes_(axis_count) {}

  void Row(const TraceRow& row) override;

  // Closes the last move's window, with `settle_peaks` (per axis, counts) when `watched_after`
  // (the rig watched the loads after a completed program), and fills each such axis's
  // residual_vibration_per_move and residual_vibration in `report`.
  void Finish(const std::vector<double>& settle_peaks, bool watched_after, SimReport* report);

 private:
  struct Axis {
    bool has_load = false;
    uint32_t move = 0;
    bool have_previous = false;
    int32_t previous_setpoint = 0;
    bool settled = false;  // a settled tick of the current move's window was seen
    double peak = 0.0;
    std::vector<std::optional<double>> per_move;
  };
  static void CloseMove(Axis& axis);

  std::vector<Axis> axes_;
};

}  // namespace glidepath::host
