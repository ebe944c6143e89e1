// `glidepath run`: plan, then the runtime loop on the real-time clock, into the fakes or a rig.
#include "run_command.h"

#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "glidepath/drivers/rig/hardware_rig.h"
#include "glidepath/host/fakes/realtime_clock.h"
#include "glidepath/host/output/sim_outputs.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/planner/stream_tick_source.h"
#include "glidepath/host/run/stop_signals.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/sim/sim_rig.h"
#include "glidepath/host/sim/simulation.h"
#include "load_scenario.h"
#include "plan_temp_file.h"
#include "rig_machine.h"
#include "sim_setup.h"

namespace glidepath::host::cli {

int RunRun(const RunArgs& args) {
  const drivers::DriverChoice choice = drivers::ParseDriverFlag(args.driver);
  // Planned and certified as `plan` does it, plan.bin to a temporary the run streams from.
  PlanTempFile plan_bin(args.scenario + " (plan)");
  std::optional<Scenario> scenario;
  const Program program =
      PlanAsItGoes(args.scenario, args.machine, args.tick_hz, [&](const Scenario& head) {
        scenario = MachineOf(head);
        PlanOptions options;
        options.tick_hz = args.tick_hz;
        options.plan_sink = &plan_bin;
        return options;
      });
  const std::vector<std::string> names = AxisNames(*scenario);

  // Everything that can refuse (the fakes' settings, the driver's map and devices) comes
  // before the first tick. The scenario's faults play into the fakes only: a real machine
  // answers its real inputs.
  std::unique_ptr<SimSetup> sim;
  std::unique_ptr<SimRig> fakes;
  std::unique_ptr<drivers::HardwareRig> rig;
  std::unique_ptr<RigMachine> machine;
  if (choice.kind == drivers::DriverChoice::Kind::kSim) {
    sim = std::make_unique<SimSetup>(ReadSimSetup(*scenario, program));
    fakes = std::make_unique<SimRig>(sim->program, sim->plants);
  } else {
    rig = drivers::HardwareRig::Create(choice, names, program.tick_hz);
    machine = std::make_unique<RigMachine>(*rig, names.size());
    for (const std::string& warning : rig->warnings())
      std::fprintf(stderr, "glidepath: warning: %s\n", warning.c_str());
  }

  PlanFileSource plan_source(plan_bin);
  Stream stream(plan_source, scenario->file);
  StreamTickSource source(stream);
  RealtimeClock clock(program.tick_hz, program.last_tick + 1);
  // Until here a signal ends the process as usual: nothing is enabled and nothing has moved.
  // From here on the loop answers it with the controlled stop.
  const SignalCounter& signals = InstallStopSignals();
  std::printf("glidepath run: %s, %llu ticks at %u Hz (%.3f s) on %s\n", scenario->file.c_str(),
              static_cast<unsigned long long>(program.last_tick + 1), program.tick_hz,
              program.duration_s(), args.driver.c_str());
  std::fflush(stdout);

  SimRunOptions run;
  run.signals = &signals;
  run.realtime = &clock;
  run.max_late_ns = static_cast<int64_t>(args.max_late_ms) * 1000000;
  const SimReport report =
      fakes ? RunSimulation(sim->program, sim->faults, source, clock, *fakes, run)
            : RunLoop(MakeSimProgram(program), source, clock, *machine, run);
  // The hash of what every drive accepted: the plan's stream_fnv1a64 when the program completed.
  std::printf("%s\nstream_fnv1a64 %s (%llu ticks streamed; the plan's %s)\n",
              JitterText(clock.Report()).c_str(), report.streamed_fnv1a64.c_str(),
              static_cast<unsigned long long>(report.streamed_ticks),
              program.certification.stream_fnv1a64.c_str());
  return ReportRunEnd(report);
}

}  // namespace glidepath::host::cli
