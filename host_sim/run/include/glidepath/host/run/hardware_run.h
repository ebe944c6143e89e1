// RunOnHardware: the tick loop of `glidepath run` on a real machine, over any TickSource and clock.
#pragma once

#include <stdint.h>

#include <string>
#include <vector>

#include "glidepath/devices/tick_clock.h"
#include "glidepath/drivers/rig/hardware_rig.h"
#include "glidepath/host/sim/tick_source.h"

namespace glidepath::host {

enum class HardwareOutcome {
  kCompleted,     // the program ran to its last tick and the drives settled
  kStopped,       // an e-stop or a limit switch brought the axes to a controlled stop
  kDeviceFailed,  // a drive or a line failed: the run ended there and the rig was stopped
  kError,         // the runtime or the clock failed, or the run overran its bound
};

const char* HardwareOutcomeName(HardwareOutcome outcome);

struct HardwareRunReport {
  HardwareOutcome outcome = HardwareOutcome::kCompleted;
  std::string message;        // one line: what ended the run
  uint64_t ticks = 0;         // ticks written to the rig
  uint64_t trigger_pulses = 0;
  uint64_t stop_request_tick = 0;  // kStopped: the tick whose inputs asked for the stop
};

// The exit status `glidepath run` gives each outcome: 0, 3, 4, 5 (2 stays bad input).
int HardwareExitCode(HardwareOutcome outcome);

// Tick 0's setpoints are the plan's start: the rig is started there (a Modbus drive standing
// elsewhere refuses). Then per tick: take the source's setpoints, wait for the tick's deadline,
// write them to the rig (a failure stops the rig and ends the run), drive the camera trigger
// as the tick says, and read the e-stop and the limit switches (a read failure counts as an
// e-stop; a limit counts while its axis moves toward it) to request the runtime's controlled
// stop, once. The run ends when the source is
// finished or stopped at rest; then the rig finishes (Modbus: the drives settle) and is stopped.
// Bounded: program ticks plus `max_stop_ticks`; no device failure can hang it (the drivers'
// timeouts bound each call).
HardwareRunReport RunOnHardware(TickSource& source, TickClock& clock, drivers::HardwareRig& rig,
                                const std::vector<std::string>& axis_names, uint64_t max_stop_ticks);

}  // namespace glidepath::host
