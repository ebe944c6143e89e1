// What `sim` and `run` share: the fakes' settings from a scenario, and how a run's end is reported.
#pragma once

#include <string>
#include <vector>

#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/sim/faults.h"
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/simulation.h"

namespace glidepath::host::cli {

// The plan as the fake machine sees it, with the scenario's "sim" and "faults" read (both throw
// InputError for a bad value, before anything runs).
struct SimSetup {
  SimProgram program;
  PlantConfig plants;
  std::vector<Fault> faults;
};
SimSetup ReadSimSetup(const Scenario& scenario, const Program& program);

// The axis names of a scenario, in axis order (the CSV columns, the driver maps' keys).
std::vector<std::string> AxisNames(const Scenario& scenario);

// One exit status for a run's end, `sim` and `run` alike: 0 completed, 3 stopped by an e-stop or
// a limit switch, 4 a device (drive) failed, 5 the runtime or the clock failed.
int SimExitCode(SimOutcome outcome);

// Prints the run's last line, `message`: on stdout when `code` is 0, otherwise on stderr as
// "glidepath: stopped: ..." (3) or "glidepath: error: ..."; returns `code`.
int ReportRunEnd(int code, const std::string& message);

}  // namespace glidepath::host::cli
