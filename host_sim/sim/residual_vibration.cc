// ResidualVibrationMeter: per move, the peak deflection of each load while its axis dwells settled.
#include "glidepath/host/sim/residual_vibration.h"

#include <algorithm>
#include <cmath>

#include "glidepath/base/assert.h"

namespace glidepath::host {

void ResidualVibrationMeter::CloseMove(Axis& axis) {
  if (axis.per_move.size() < axis.move) axis.per_move.resize(axis.move);
  axis.per_move.push_back(axis.settled ? std::optional<double>(axis.peak) : std::nullopt);
  axis.settled = false;
  axis.peak = 0.0;
}

void ResidualVibrationMeter::Row(const TraceRow& row) {
  GLIDEPATH_ASSERT(row.axis_count == axes_.size());
  for (size_t i = 0; i < axes_.size(); ++i) {
    const TraceAxis& t = row.axes[i];
    Axis& a = axes_[i];
    if (!t.has_load) continue;
    a.has_load = true;
    if (row.move != a.move) {
      CloseMove(a);
      a.move = row.move;
    }
    const bool moved = a.have_previous && t.setpoint != a.previous_setpoint;
    a.have_previous = true;
    a.previous_setpoint = t.setpoint;
    if (moved) {  // not settled yet: the window starts again after the last change
      a.settled = false;
      a.peak = 0.0;
    } else if (row.dwell) {
      a.settled = true;
      a.peak = std::max(a.peak, std::fabs(t.load - t.actual));
    }
  }
}

void ResidualVibrationMeter::Finish(const std::vector<double>& settle_peaks, bool watched_after,
                                    SimReport* report) {
  GLIDEPATH_ASSERT(settle_peaks.size() == axes_.size() && report->axes.size() == axes_.size());
  for (size_t i = 0; i < axes_.size(); ++i) {
    Axis& a = axes_[i];
    if (!a.has_load) continue;
    if (watched_after) {  // after the program every target is held: all of it is settled
      a.settled = true;
      a.peak = std::max(a.peak, settle_peaks[i]);
    }
    CloseMove(a);
    AxisRunSummary& summary = report->axes[i];
    summary.has_resonance = true;
    summary.residual_vibration_per_move = a.per_move;
    summary.residual_vibration.reset();
    for (const std::optional<double>& peak : a.per_move) {
      if (peak && (!summary.residual_vibration || *peak > *summary.residual_vibration))
        summary.residual_vibration = peak;
    }
  }
}

}  // namespace glidepath::host
