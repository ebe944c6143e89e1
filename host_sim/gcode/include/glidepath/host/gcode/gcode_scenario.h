// A G-code program as a scenario: toolpath moves turned into scenario moves, one function deciding how.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/host/gcode/machine.h"
#include "glidepath/host/gcode/toolpath.h"
#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host {

// THE conversion of one rapid or feed toolpath move into a scenario move object: the pieces as
// a "cubic" path, the profile {"type": "optimal"} with the feed as "v_path" (a rapid: the axes'
// limits alone), and "blend": the tolerance of G64 [P] (none under G61 and G61.1: an exact stop).
nlohmann::json ScenarioMoveOf(const ToolpathMove& motion, const Machine& machine);

struct GcodeScenario {
  Scenario scenario;               // the machine's, with the program's moves (and their blocks: move_sources)
  std::vector<std::string> notes;  // the reader's, and what the conversion dropped
  nlohmann::json moves_json;       // the scenario's "moves" (kept when asked: `glidepath import`)
};

// Reads `program_file` block by block and turns it into a scenario for `machine`: each motion
// (ScenarioMoveOf) a move; dwells and pauses add to the dwell of the move before, a trigger
// (M240) sets its trigger_pulse_s and rests that long. A dwell or trigger before any motion has no
// move to hold and is dropped with a note. Throws InputError "FILE:LINE:COLUMN" for the
// program's errors (GcodeReader), and for a program without motion.
GcodeScenario ReadGcodeScenario(const std::string& program_file, const Machine& machine, bool keep_json);

// Whether `file` names a G-code program by its extension (.ngc .nc .gcode .g .tap, any case).
bool IsGcodeFile(const std::string& file);

}  // namespace glidepath::host
