// `glidepath run`: a scenario in real time on the host clock, on the fakes or on real devices.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace glidepath::host::cli {

struct RunArgs {
  std::string scenario;
  std::string machine;  // --machine, for a G-code program
  std::string driver = "sim";  // sim | modbus:MAPFILE | gpio:MAPFILE
  std::optional<uint32_t> tick_hz;
  uint32_t max_late_ms = 20;  // a tick later than this after its deadline stops the run; 0: off
};

// Plans the scenario, then runs its stream on the host clock (absolute deadlines) through the
// fakes (`sim`, with the scenario's "sim" and "faults") or a HardwareRig (Modbus or GPIO).
// SIGINT, SIGTERM and SIGHUP request the controlled stop (a second one holds at once).
// Throws InputError for bad input: the scenario, the map, a missing device (exit 2, nothing
// moved). Returns RunExitStatus: 0 completed, 3 stopped (an e-stop, a limit, a signal), 4 a
// device failed (the message names the drive, the register and the error), 5 the runtime or
// the clock failed (a tick later than max_late_ms).
int RunRun(const RunArgs& args);

}  // namespace glidepath::host::cli
