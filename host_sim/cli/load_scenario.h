// The program a command runs: a scenario JSON file, or a G-code program on a machine file.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host::cli {

// Reads `file`, at the --tick-hz override when given (keyframes fall on the ticks of the rate
// that runs them): a G-code program (IsGcodeFile) on the machine file `machine`, which it needs,
// or else a scenario, which takes no machine. The G-code reader's notes go to *notes. Throws
// InputError for bad input.
Scenario LoadScenario(const std::string& file, const std::string& machine,
                      std::optional<uint32_t> tick_hz, std::vector<std::string>* notes = nullptr);

// What takes a program's outcome as it is planned (PlanOptions: plan_sink, which it must give,
// on_move, observer), set up once the program's machine is known: `head`, the scenario (a
// G-code program's machine, named after the program, without moves).
using PlanTakers = std::function<PlanOptions(const Scenario& head)>;

// `file` (read as LoadScenario reads it) planned with the options `takers` gives, keep_moves
// false, so that the memory does not grow with the program: a G-code program as its blocks are
// read (GcodeMoves: an error at a move names its block), a scenario file's moves dropped once
// planned. A shaped program (any axis with a shaper) is planned whole, since shaping convolves
// it, and then handed over the same way: its bytes to plan_sink, its moves to on_move. The
// loader's notes go first in the Program's notes. Throws InputError for bad input; what the
// takers throw goes through.
Program PlanAsItGoes(const std::string& file, const std::string& machine,
                     std::optional<uint32_t> tick_hz, const PlanTakers& takers);

// The scenario's machine: everything but its moves.
Scenario MachineOf(const Scenario& scenario);

// PlanScenario, where an error at a G-code program's move names the block that made it
// (FILE:LINE:COLUMN, AtMoveSource) rather than its /moves/N.
Program PlanLoaded(const Scenario& scenario, const PlanOptions& options);

// `glidepath import PROGRAM --machine MACHINE.json`: prints the equivalent scenario JSON.
int RunImport(const std::string& program, const std::string& machine);

}  // namespace glidepath::host::cli
