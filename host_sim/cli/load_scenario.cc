// LoadScenario: one place where a command's input file becomes a Scenario; `glidepath import`.
#include "load_scenario.h"

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "glidepath/common/input_error.h"
#include "glidepath/host/gcode/gcode_scenario.h"
#include "glidepath/host/gcode/machine.h"
#include "glidepath/host/output/plan_reports.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/scenario/json_input.h"

namespace glidepath::host::cli {

namespace {

void RequireMachine(const std::string& file, const std::string& machine) {
  if (machine.empty()) throw InputError(file, "", "a G-code program needs --machine MACHINE.json");
}

Machine ReadGcodeMachine(const std::string& file, const std::string& machine,
                         std::optional<uint32_t> tick_hz) {
  RequireMachine(file, machine);
  return ReadMachineFile(machine, tick_hz);
}

}  // namespace

Scenario LoadScenario(const std::string& file, const std::string& machine,
                      std::optional<uint32_t> tick_hz, std::vector<std::string>* notes) {
  if (!IsGcodeFile(file)) {
    if (!machine.empty())
      throw InputError("--machine", "",
                       "is for G-code programs (.ngc .nc .gcode .g .tap), not " + file);
    return ReadScenarioFile(file, tick_hz);
  }
  GcodeScenario program = ReadGcodeScenario(file, ReadGcodeMachine(file, machine, tick_hz), false);
  if (notes) *notes = program.notes;
  return std::move(program.scenario);
}

Program PlanLoaded(const Scenario& scenario, const PlanOptions& options) {
  try {
    return PlanScenario(scenario, options);
  } catch (const InputError& e) {
    throw AtMoveSource(scenario, e);
  }
}

Scenario MachineOf(const Scenario& scenario) {
  Scenario machine;
  machine.file = scenario.file;
  machine.description = scenario.description;
  machine.tick_hz = scenario.tick_hz;
  machine.tolerance_counts = scenario.tolerance_counts;
  machine.axes = scenario.axes;
  machine.faults = scenario.faults;
  machine.sim = scenario.sim;
  return machine;
}

namespace {

bool HasShaper(const std::vector<AxisSpec>& axes) {
  for (const AxisSpec& axis : axes) {
    if (axis.shaper) return true;
  }
  return false;
}

// A program planned whole (shaped) handed to the takers as a streamed one is: bytes, then moves.
void HandOver(Program& program, const PlanOptions& options) {
  options.plan_sink->Append(program.blob.data(), program.blob.size());
  for (const PlannedMove& move : program.moves) {
    if (options.on_move) options.on_move(program, move);
  }
  std::vector<uint8_t>().swap(program.blob);
  std::vector<PlannedMove>().swap(program.moves);
}

PlanOptions Taken(const PlanTakers& takers, const Scenario& head) {
  PlanOptions options = takers(head);
  if (options.plan_sink == nullptr) throw std::logic_error("PlanAsItGoes: no plan_sink");
  options.keep_moves = false;
  return options;
}

void NotesFirst(Program& program, const std::vector<std::string>& notes) {
  program.notes.insert(program.notes.begin(), notes.begin(), notes.end());
}

}  // namespace

Program PlanAsItGoes(const std::string& file, const std::string& machine_file,
                     std::optional<uint32_t> tick_hz, const PlanTakers& takers) {
  if (IsGcodeFile(file)) {
    const Machine machine = ReadGcodeMachine(file, machine_file, tick_hz);
    if (!HasShaper(machine.scenario.axes)) {
      GcodeMoves moves(file, machine);
      const PlanOptions options = Taken(takers, moves.head());
      Program program;
      try {
        program = PlanMoves(moves.head(), moves, options);
      } catch (const InputError& e) {
        throw moves.AtMove(e);
      }
      NotesFirst(program, moves.notes());
      return program;
    }
  }
  std::vector<std::string> notes;
  const Scenario scenario = LoadScenario(file, machine_file, tick_hz, &notes);
  const PlanOptions options = Taken(takers, scenario);
  Program program = PlanLoaded(scenario, options);
  if (HasShaper(scenario.axes)) HandOver(program, options);
  NotesFirst(program, notes);
  return program;
}

int RunImport(const std::string& program, const std::string& machine_file) {
  if (!IsGcodeFile(program))
    throw InputError(program, "", "import reads G-code programs (.ngc .nc .gcode .g .tap)");
  RequireMachine(program, machine_file);
  const Machine machine = ReadMachineFile(machine_file, std::nullopt);
  // The whole program read and checked first, each move's object to a temporary as it comes
  // (memory flat in the program's length), so that a bad block prints nothing.
  JsonRows moves("import");
  GcodeMoves read(program, machine, [&moves](const nlohmann::json& move) { moves.Add(move); });
  while (read.Next()) {
  }
  // The machine file's own keys, then the moves: a scenario that plans as the program does.
  nlohmann::json scenario = ParseJsonText(ReadTextFile(machine_file), machine_file);
  scenario.erase("gcode");
  scenario["description"] = "imported from " + program;
  scenario["moves"] = JsonRows::Marker();
  moves.Write(std::cout, scenario);
  std::cout.flush();
  for (const std::string& note : read.notes()) std::fprintf(stderr, "note: %s\n", note.c_str());
  return 0;
}

}  // namespace glidepath::host::cli
