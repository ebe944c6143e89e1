// Stream: the core runtime (PlanRunner) on the host, over a plan blob, one tick at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "glidepath/devices/setpoint.h"
#include "glidepath/plan/plan_error.h"
#include "glidepath/planner/plan_runner.h"

namespace glidepath::host {

// The host's capacities for the core runtime: generous, since the host has the RAM; the planner
// refuses moves beyond them. (A firmware picks its own, usually far smaller.)
inline constexpr int kHostMaxAxes = 8;
inline constexpr uint32_t kHostQueueCapacity = 64;
inline constexpr uint32_t kHostMaxPieces = 8192;
inline constexpr uint32_t kHostMaxSpans = 16384;
inline constexpr uint32_t kHostMaxEntries = uint32_t{1} << 18;

using HostPlanRunner = PlanRunner<kHostMaxAxes, kHostQueueCapacity>;

// The JSON-pointer-like place of a plan error ("/header/version", "/moves/3/table"), and a
// message for it.
std::string PlanErrorPointer(const PlanError& error);
std::string PlanErrorMessage(const PlanError& error);

// Runs a plan exactly as a firmware would: PlanRunner with the planner stage kept ahead of the
// interpolator (the queue is refilled before every tick, so a host run never underruns). The
// simulator drives it tick by tick with fake devices; the certifier and `glidepath sim` read
// its setpoints and its exact (unrounded) positions.
class Stream {
 public:
  // Validates the blob (kept inside). Throws InputError(file, pointer, message) for a corrupt,
  // truncated or inconsistent blob, or one beyond the host's capacities.
  Stream(std::vector<uint8_t> blob, const std::string& file);
  // Over a plan that arrives through `source` (which must outlive the stream) while it runs:
  // PlanRunner::LoadStream, once the header and the first move are there. Throws InputError as
  // the other constructor does, and for a first move that has not arrived.
  Stream(PlanByteSource& source, const std::string& file);
  ~Stream();
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;

  uint32_t axis_count() const { return runner_->axis_count(); }
  uint32_t tick_hz() const { return runner_->header().tick_hz; }
  // The program's last tick (ticks run 0 .. last_tick()).
  uint64_t last_tick() const { return runner_->last_tick(); }
  bool done() const { return runner_->next_tick() > runner_->last_tick(); }

  // The next tick's setpoints into `out` (resized to axis_count()). Throws std::runtime_error
  // if the core's planner stage fails (never for a plan `glidepath plan` wrote).
  TickInfo Tick(std::vector<AxisSetpoint>& out);
  // Axis i's exact position after the last tick, in counts (Q32.32 as a double).
  double ExactPosition(uint32_t axis) const;

  // The runtime itself, for fault injection (RequestStop, HoldNow, AcknowledgeStop, ...).
  HostPlanRunner& runner() { return *runner_; }
  const std::vector<uint8_t>& blob() const { return blob_; }

 private:
  [[noreturn]] static void Refuse(Status status, const PlanError& error, const std::string& file);

  std::vector<uint8_t> blob_;
  std::unique_ptr<HostPlanRunner> runner_;
};

}  // namespace glidepath::host
