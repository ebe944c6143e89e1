// LoadScenario: one place where a command's input file becomes a Scenario; `glidepath import`.
#include "load_scenario.h"

#include <cstdio>

#include "glidepath/common/input_error.h"
#include "glidepath/host/gcode/gcode_scenario.h"
#include "glidepath/host/gcode/machine.h"
#include "glidepath/host/scenario/json_input.h"

namespace glidepath::host::cli {

namespace {

void RequireMachine(const std::string& file, const std::string& machine) {
  if (machine.empty()) throw InputError(file, "", "a G-code program needs --machine MACHINE.json");
}

Machine ReadGcodeMachine(const std::string& file, const std::string& machine, std::optional<uint32_t> tick_hz) {
  RequireMachine(file, machine);
  return ReadMachineFile(machine, tick_hz);
}

}  // namespace

Scenario LoadScenario(const std::string& file, const std::string& machine, std::optional<uint32_t> tick_hz,
                      std::vector<std::string>* notes) {
  if (!IsGcodeFile(file)) {
    if (!machine.empty()) throw InputError("--machine", "", "is for G-code programs (.ngc .nc .gcode .g .tap), not " + file);
    return ReadScenarioFile(file, tick_hz);
  }
  GcodeScenario program = ReadGcodeScenario(file, ReadGcodeMachine(file, machine, tick_hz), false);
  if (notes) *notes = program.notes;
  return std::move(program.scenario);
}

std::optional<Program> WithGcodeAsItGoes(const std::string& file, const std::string& machine_file,
                                         std::optional<uint32_t> tick_hz, const PlanUse& use) {
  if (!IsGcodeFile(file)) return std::nullopt;
  const Machine machine = ReadGcodeMachine(file, machine_file, tick_hz);
  for (const AxisSpec& axis : machine.scenario.axes) {
    if (axis.shaper) return std::nullopt;
  }
  GcodeMoves moves(file, machine);
  const PlanWith plan = [&moves](const PlanOptions& options) {
    try {
      return PlanMoves(moves.head(), moves, options);
    } catch (const InputError& e) {
      throw moves.AtMove(e);
    }
  };
  return use(plan, [&moves] { return moves.notes(); });
}

Program PlanLoaded(const Scenario& scenario, const PlanOptions& options) {
  try {
    return PlanScenario(scenario, options);
  } catch (const InputError& e) {
    throw AtMoveSource(scenario, e);
  }
}

int RunImport(const std::string& program, const std::string& machine_file) {
  if (!IsGcodeFile(program)) throw InputError(program, "", "import reads G-code programs (.ngc .nc .gcode .g .tap)");
  RequireMachine(program, machine_file);
  const Machine machine = ReadMachineFile(machine_file, std::nullopt);
  const GcodeScenario read = ReadGcodeScenario(program, machine, true);
  // The machine file's own keys, then the moves: a scenario that plans as the program does.
  nlohmann::json scenario = ParseJsonText(ReadTextFile(machine_file), machine_file);
  scenario.erase("gcode");
  scenario["description"] = "imported from " + program;
  scenario["moves"] = read.moves_json;
  std::printf("%s\n", scenario.dump(2).c_str());
  for (const std::string& note : read.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  return 0;
}

}  // namespace glidepath::host::cli
