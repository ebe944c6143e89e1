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
Scenario LoadScenario(const std::string& file, const std::string& machine, std::optional<uint32_t> tick_hz,
                      std::vector<std::string>* notes = nullptr);

// A way to plan a program with given options, and the notes of the loader that read it
// (complete once it has been planned).
using PlanWith = std::function<Program(const PlanOptions&)>;
using LoaderNotes = std::function<std::vector<std::string>()>;
using PlanUse = std::function<Program(const PlanWith&, const LoaderNotes&)>;

// A G-code program `file` on the machine file `machine`, planned as its blocks are read
// (GcodeMoves: PlanMoves pulls them; an error at a move names its block): returns what `use`
// makes of it. Nothing (`use` not called) for a file that is not G-code (IsGcodeFile), and when
// the machine has a shaper: shaping needs the whole program (LoadScenario, PlanLoaded). Throws InputError for bad input.
std::optional<Program> WithGcodeAsItGoes(const std::string& file, const std::string& machine,
                                         std::optional<uint32_t> tick_hz, const PlanUse& use);

// PlanScenario, where an error at a G-code program's move names the block that made it
// (FILE:LINE:COLUMN, AtMoveSource) rather than its /moves/N.
Program PlanLoaded(const Scenario& scenario, const PlanOptions& options);

// `glidepath import PROGRAM --machine MACHINE.json`: prints the equivalent scenario JSON.
int RunImport(const std::string& program, const std::string& machine);

}  // namespace glidepath::host::cli
