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
};

// Plans the scenario, then runs its stream on the host clock (absolute deadlines) through the
// fakes (`sim`, with the scenario's "sim" and "faults") or a HardwareRig (Modbus or GPIO).
// Throws InputError for bad input: the scenario, the map, a missing device (exit 2, nothing
// moved). Returns 0 when the program completed, 3 when an e-stop or limit stopped it, 4 when a device failed (the
// message names the drive, the register and the error), 5 when the runtime or clock failed.
int RunRun(const RunArgs& args);

}  // namespace glidepath::host::cli
