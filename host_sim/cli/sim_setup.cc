// The fakes' settings from a scenario, and the exit status and last line of a run.
#include "sim_setup.h"

#include <cstdio>

#include "glidepath/common/input_file.h"
#include "glidepath/host/planner/stream_tick_source.h"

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

const char* RunEndWord(SimOutcome outcome) {
  switch (outcome) {
    case SimOutcome::kCompleted: return "completed";
    case SimOutcome::kStopped: return "stopped";
    case SimOutcome::kDriveFailed:
    case SimOutcome::kError: return "failed";
    case SimOutcome::kInterrupted: return "interrupted";
  }
  return "failed";
}

int ReportRunEnd(const SimReport& report) {
  const int code = RunExitStatus(report.outcome, report.signal);
  if (code == 0) {
    std::printf("%s\n", EscapeControlCharacters(report.message).c_str());
  } else {
    std::fprintf(stderr, "glidepath: %s: %s\n", RunEndWord(report.outcome), EscapeControlCharacters(report.message).c_str());
  }
  return code;
}

}  // namespace glidepath::host::cli
