// Faults: the scenario's scripted "faults" list, read and checked against the program.
#pragma once

#include <stdint.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/sim_program.h"

namespace glidepath::host {

enum class FaultType {
  kEstop,         // the e-stop input goes active
  kLimit,         // the axis's limit switch input goes active
  kDriveTimeout,  // the axis's servo drive stops answering
  kDriveError,    // the axis's servo drive reports a fault
  kStarve,        // the main loop stops feeding the segment queue for duration_s
};

const char* FaultTypeName(FaultType type);

// Which switch a limit fault presses: the one ahead of the axis (its setpoints' direction at the
// fault, max when standing), or the one the scenario names.
enum class FaultEnd : uint8_t { kAhead, kMin, kMax };

struct Fault {
  FaultType type = FaultType::kEstop;
  double at_s = 0.0;      // time since tick 0, on the run's clock
  uint64_t at_tick = 0;   // round(at_s * tick_hz)
  int axis = -1;          // for kLimit, kDriveTimeout, kDriveError
  FaultEnd end = FaultEnd::kAhead;  // for kLimit
  double duration_s = 0.0;      // for kStarve
  uint64_t duration_ticks = 0;  // max(1, round(duration_s * tick_hz))
  std::string message;          // for kDriveError: what the drive reports
};

// Reads the scenario's optional "faults" array (nullptr when absent: none). Each entry:
//   {"at_s": T, "type": "estop"}
//   {"at_s": T, "type": "limit", "axis": "NAME", "end": "min"|"max"}  (end optional: the switch ahead)
//   {"at_s": T, "type": "drive_timeout", "axis": "NAME"}            (a servo axis)
//   {"at_s": T, "type": "drive_error", "axis": "NAME", "message": "..."}  (message optional)
//   {"at_s": T, "type": "starve", "duration_s": D}
// T must lie within the program (0 <= T <= its duration). Every fault but starve ends in a
// controlled stop, planned from each axis's a_max, so those need a_max on every axis.
// Sorted by time (stable).
// Throws InputError naming the file and the JSON pointer (under /faults).
std::vector<Fault> ParseFaults(const nlohmann::json* faults, const std::string& file,
                               const SimProgram& program, const PlantConfig& plants);

}  // namespace glidepath::host
