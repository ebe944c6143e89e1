// Fuzz target: scenario file text → every reader of it: the scenario itself, each move's path and
// profile, and the simulator's "sim" and "faults" objects. Bad input must end in an InputError that
// keeps its contract; a crash, a sanitizer report, any other exception or a hang is a finding.
// (Planning is not run: its cost grows with the program, which a fuzzer would only report as slow.)
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/scenario/timing.h"
#include "glidepath/host/sim/faults.h"
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/common/input_error.h"
#include "input_error_contract.h"

namespace {

namespace host = glidepath::host;

constexpr const char* kFile = "fuzz.json";

// The program the simulator's readers check against: the axes, and the program's ticks from each
// move's given duration (1 s for the computed ones, which need the planner).
host::SimProgram ProgramOf(const host::Scenario& scenario,
                           const std::vector<host::ProfileSpec>& profiles) {
  host::SimProgram program;
  program.tick_hz = scenario.tick_hz;
  for (const host::AxisSpec& axis : scenario.axes) {
    program.axes.push_back({axis.name, axis.unit, axis.counts_per_unit, axis.v_max, axis.a_max});
  }
  uint64_t tick = 0;
  for (std::size_t i = 0; i < scenario.moves.size(); ++i) {
    const host::MoveSpec& move = scenario.moves[i];
    const double duration = profiles[i].duration_s > 0 ? profiles[i].duration_s : 1.0;
    const uint64_t end_tick = tick + host::MoveTicks(duration, scenario.tick_hz, host::DurationKind::kGiven,
                                                     kFile, move.pointer + "/profile/duration_s");
    tick = end_tick + host::DwellTicks(move.dwell_s, scenario.tick_hz, kFile, move.pointer + "/dwell_s");
  }
  program.program_ticks = tick + 1;
  return program;
}

void ReadEverything(const std::string& text) {
  // The scenario reader runs ParsePath and ParseProfile on every move itself.
  const host::Scenario scenario = host::ParseScenario(text, kFile);
  std::vector<host::ProfileSpec> profiles;
  for (const host::MoveSpec& move : scenario.moves) profiles.push_back(move.profile);
  const host::SimProgram program = ProgramOf(scenario, profiles);
  const host::PlantConfig plants =
      host::ParsePlantConfig(scenario.sim ? &*scenario.sim : nullptr, kFile, program);
  host::ParseFaults(scenario.faults ? &*scenario.faults : nullptr, kFile, program, plants);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ReadEverything(text);
  } catch (const glidepath::InputError& error) {
    // Lenient parse (duplicates allowed, no exceptions) to check that the pointer names a value.
    glidepath::fuzz::CheckInputError(error, kFile, nlohmann::json::parse(text, nullptr, false));
  } catch (const std::exception& other) {
    glidepath::fuzz::Finding(std::string("exception other than InputError: ") + other.what());
  }
  return 0;
}
