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

// The run's last line: on stdout when it completed, otherwise on stderr as "glidepath:
// stopped: ..." (exit 3), "glidepath: failed: ..." (4, 5) or "glidepath: interrupted: ..."
// (a signal in virtual time: 130, 143). Returns RunExitStatus.
int ReportRunEnd(const SimReport& report);

}  // namespace glidepath::host::cli
