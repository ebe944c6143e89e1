// `glidepath run`: plan, then stream on the real-time clock into the fakes or a hardware rig.
#include "run_command.h"

#include <cstdio>
#include <memory>
#include <vector>

#include "glidepath/drivers/rig/hardware_rig.h"
#include "glidepath/host/fakes/realtime_clock.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/planner/stream_tick_source.h"
#include "glidepath/host/run/hardware_run.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/sim/faults.h"
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/sim_rig.h"
#include "glidepath/host/sim/simulation.h"

namespace glidepath::host::cli {

namespace {

// How long a controlled stop may take beyond the program before the run counts as hung.
constexpr uint64_t kStopAllowanceSeconds = 60;

void PrintJitter(const JitterReport& j) {
  std::printf("tick jitter: min %.1f us, median %.1f us, p99 %.1f us, max %.1f us; %llu of %llu ticks late\n",
              j.min_ns / 1e3, j.median_ns / 1e3, j.p99_ns / 1e3, j.max_ns / 1e3,
              static_cast<unsigned long long>(j.overruns), static_cast<unsigned long long>(j.ticks));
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

// Prints the run's last line: stdout when it completed, stderr otherwise.
int Finish(int code, const std::string& message) {
  if (code == 0) {
    std::printf("%s\n", message.c_str());
  } else {
    std::fprintf(stderr, "glidepath: %s: %s\n", code == 3 ? "stopped" : "error", message.c_str());
  }
  return code;
}

}  // namespace

int RunRun(const RunArgs& args) {
  const drivers::DriverChoice choice = drivers::ParseDriverFlag(args.driver);
  const Scenario scenario = ReadScenarioFile(args.scenario);
  PlanOptions options;
  options.tick_hz = args.tick_hz;
  const Program program = PlanScenario(scenario, options);
  std::vector<std::string> names;
  for (const AxisSpec& axis : program.axes) names.push_back(axis.name);

  // Everything that can refuse (the fakes' settings, the driver's map and devices) comes
  // before the first tick.
  const SimProgram sim_program = MakeSimProgram(program);
  std::unique_ptr<SimRig> fakes;
  std::vector<Fault> faults;
  std::unique_ptr<drivers::HardwareRig> rig;
  if (choice.kind == drivers::DriverChoice::Kind::kSim) {
    const PlantConfig plants = ParsePlantConfig(scenario.sim ? &*scenario.sim : nullptr, scenario.file, sim_program);
    faults = ParseFaults(scenario.faults ? &*scenario.faults : nullptr, scenario.file, sim_program, plants);
    fakes = std::make_unique<SimRig>(sim_program, plants);
  } else {
    rig = drivers::HardwareRig::Create(choice, names, program.tick_hz);
    for (const std::string& warning : rig->warnings()) std::fprintf(stderr, "glidepath: warning: %s\n", warning.c_str());
  }

  Stream stream(program.blob, scenario.file);
  StreamTickSource source(stream);
  RealtimeClock clock(program.tick_hz, program.last_tick + 1);
  std::printf("glidepath run: %s, %llu ticks at %u Hz (%.3f s) on %s\n", scenario.file.c_str(),
              static_cast<unsigned long long>(program.last_tick + 1), program.tick_hz, program.duration_s(),
              args.driver.c_str());
  std::fflush(stdout);

  int code = 0;
  std::string message;
  if (fakes) {
    const SimReport report = RunSimulation(sim_program, faults, source, clock, *fakes, SimRunOptions{});
    code = SimExitCode(report.outcome);
    message = report.message;
  } else {
    const HardwareRunReport report =
        RunOnHardware(source, clock, *rig, names, uint64_t{program.tick_hz} * kStopAllowanceSeconds);
    code = HardwareExitCode(report.outcome);
    message = report.message;
  }
  PrintJitter(clock.Report());
  return Finish(code, message);
}

}  // namespace glidepath::host::cli
