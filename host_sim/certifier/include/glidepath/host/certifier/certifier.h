// Certify: the core's stream, run on the host from the plan blob, against the reference, tick by tick.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "glidepath/devices/setpoint.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/planner/plan_runner.h"

namespace glidepath::host {

// One tick as the certifier saw it, for outputs that ride on the same run (setpoints.csv).
struct TickView {
  uint64_t tick = 0;
  TickInfo info;
  const std::vector<AxisSetpoint>* setpoints = nullptr;  // what the core emitted (counts)
  const double* exact_counts = nullptr;                  // the core's unrounded positions
  const double* reference_counts = nullptr;              // the reference x counts_per_unit
};

class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void OnTick(const TickView& tick) = 0;
};

// Runs `program.blob` through the core runtime (host Stream: plan reader, planner stage, segment
// queue, interpolator) and walks the reference along the program's timeline (each move's ticks
// j = 0..K at tau = j / K, its first tick shared with the tick before; each dwell holding the
// move's end). Fills program.certification and each move's maxima; the FNV-1a 64 hash covers
// every setpoint as little-endian int32, tick by tick, axis by axis. Does not judge: the caller
// compares max_deviation_counts with bound_counts.
void Certify(Program& program, TickObserver* observer = nullptr);

// The same against any reference of the whole program: reference_at(tick, counts) writes every
// axis's reference at that program tick, in counts. Each tick's deviation counts toward the
// move the stream says it belongs to (TickInfo::move). The shaped program is certified so.
void CertifyAgainst(Program& program, const std::function<void(uint64_t, double*)>& reference_at,
                    TickObserver* observer = nullptr);

}  // namespace glidepath::host
