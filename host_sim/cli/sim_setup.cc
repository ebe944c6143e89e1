// The fakes' settings from a scenario, and the exit status and last line of a run.
#include "sim_setup.h"

#include <cstdio>

#include "glidepath/drivers/input_file.h"
#include "glidepath/host/planner/stream_tick_source.h"
#include "glidepath/host/run/hardware_run.h"

namespace glidepath::host::cli {

SimSetup ReadSimSetup(const Scenario& scenario, const Program& program) {
  SimSetup setup;
  setup.program = MakeSimProgram(program);
  setup.plants = ParsePlantConfig(scenario.sim ? &*scenario.sim : nullptr, scenario.file, setup.program);
  setup.faults = ParseFaults(scenario.faults ? &*scenario.faults : nullptr, scenario.file, setup.program, setup.plants);
  return setup;
}

std::vector<std::string> AxisNames(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const AxisSpec& axis : scenario.axes) names.push_back(axis.name);
  return names;
}

int SimExitCode(SimOutcome outcome) {
  switch (outcome) {
    case SimOutcome::kCompleted: return HardwareExitCode(HardwareOutcome::kCompleted);
    case SimOutcome::kStopped: return HardwareExitCode(HardwareOutcome::kStopped);
    case SimOutcome::kDriveFailed: return HardwareExitCode(HardwareOutcome::kDeviceFailed);
    case SimOutcome::kError: return HardwareExitCode(HardwareOutcome::kError);
  }
  return HardwareExitCode(HardwareOutcome::kError);
}

int ReportRunEnd(int code, const std::string& message) {
  if (code == 0) {
    std::printf("%s\n", EscapeControlCharacters(message).c_str());
  } else {
    // A drive's own message may hold any bytes: one escaped line, as InputError's are.
    std::fprintf(stderr, "glidepath: %s: %s\n", code == HardwareExitCode(HardwareOutcome::kStopped) ? "stopped" : "error",
                 EscapeControlCharacters(message).c_str());
  }
  return code;
}

}  // namespace glidepath::host::cli
