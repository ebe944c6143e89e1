// StreamTickSource: the plan's runtime as the simulation loop's TickSource.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/tick_source.h"

namespace glidepath::host {

// Drives a Stream one tick at a time for RunSimulation: while feeding, the planner stage refills
// the segment queue before each tick, as a firmware's main loop would; SetFeeding(false)
// starves it (the interpolator then holds and counts the underrun). RequestStop() is the
// interpolator's controlled stop with the plan's per-axis a_max. It hashes every setpoint it
// hands out (FNV-1a 64 as stream_fnv1a64), so a run can show that the devices got the plan's stream.
class StreamTickSource final : public TickSource {
 public:
  explicit StreamTickSource(Stream& stream) : stream_(stream) {}

  std::size_t axis_count() const override { return stream_.axis_count(); }
  uint64_t program_ticks() const override { return stream_.last_tick() + 1; }
  Result<TickStatus> Next(Span<AxisSetpoint> out) override;
  void SetFeeding(bool feeding) override { feeding_ = feeding; }
  Status RequestStop() override;
  uint64_t underrun_ticks() const override;
  const char* last_error() const override { return error_.c_str(); }

  // FNV-1a 64 over the setpoints handed out so far, tick by tick, axis by axis (little-endian
  // int32): equal to the plan's stream_fnv1a64 when the whole program ran.
  std::string streamed_fnv1a64() const { return streamed_.Hex(); }
  uint64_t streamed_ticks() const { return streamed_ticks_; }

 private:
  Stream& stream_;
  bool feeding_ = true;
  std::string error_;
  Fnv1a64 streamed_;
  uint64_t streamed_ticks_ = 0;
};

// What the simulation needs to know of a planned program: its axes, tick rate and length.
SimProgram MakeSimProgram(const Program& program);

// The "optimal" moves' path speed against the program's time, beside the maximum-velocity curve.
std::vector<PathSpeedPoint> PathSpeedOverTime(const Program& program);
// One move's part of it (none for a move that is not "optimal").
std::vector<PathSpeedPoint> PathSpeedOf(const Program& program, const PlannedMove& move);

}  // namespace glidepath::host
