// A G-code program as a scenario: toolpath moves turned into scenario moves, one function deciding how.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/host/gcode/machine.h"
#include "glidepath/host/gcode/toolpath.h"
#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host {

// THE conversion of one rapid or feed toolpath move into a scenario move object ("path" and
// "profile"): the pieces as a "cubic" path, and today an exact stop (every block starts and ends
// at rest, as G61 does) with a "trapezoid" profile whose v_max is the feed (a rapid's: the axes'
// limits alone) and whose v_max and a_max along the path are capped so that no axis exceeds its
// own on a straight move, with "fit" stretching the move where curvature needs it. The blend
// tolerance the move carries is not used yet: with the `optimal` profile and "blend" of the
// continuous planner this function alone changes (the profile becomes
// {"type": "optimal", "v_path": feed} and the move gains "blend": tolerance).
nlohmann::json ScenarioMoveOf(const ToolpathMove& motion, const Machine& machine);

struct GcodeScenario {
  Scenario scenario;               // the machine's, with the program's moves
  std::vector<std::string> notes;  // the reader's, and what the conversion dropped
  std::vector<int> move_lines;     // the program line of each scenario move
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
