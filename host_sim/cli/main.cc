// glidepath: the command line. Bad input prints "glidepath: error: FILE: /pointer: message", exit 2.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "commands.h"
#include "load_scenario.h"
#include "glidepath/drivers/input_error.h"
#include "glidepath/host/scenario/scenario.h"
#include "run_command.h"

namespace {

constexpr int kBadInput = 2;

int Main(int argc, char** argv) {
  using namespace glidepath::host;
  CLI::App app{"glidepath: fixed-point trajectories, planned, certified and streamed"};
  app.require_subcommand(1);
  cli::PlanArgs plan_args, sim_args;
  double plan_hz = 0, sim_hz = 0;
  std::string stream_plan, stream_out, length_file, compare_file, demo_out = "glidepath-demo";
  bool compare_json = false;

  CLI::App* plan = app.add_subcommand("plan", "plan and certify SCENARIO: DIR/plan.bin, plan.h, report.json");
  plan->add_option("scenario", plan_args.scenario, "scenario JSON file")->required();
  plan->add_option("-o,--output", plan_args.out_dir, "output directory")->required();
  CLI::Option* plan_hz_option = plan->add_option("--tick-hz", plan_hz, "override the scenario's tick_hz");
  plan->add_option("--machine", plan_args.machine, "machine file for a G-code PROGRAM (.ngc .nc .gcode .g .tap)");

  CLI::App* sim = app.add_subcommand("sim", "plan, certify, stream SCENARIO through fake devices: DIR/setpoints.csv, summary.json, trace.csv, plot.svg");
  sim->add_option("scenario", sim_args.scenario, "scenario JSON file")->required();
  sim->add_option("-o,--output", sim_args.out_dir, "output directory")->required();
  CLI::Option* sim_hz_option = sim->add_option("--tick-hz", sim_hz, "override the scenario's tick_hz");
  sim->add_option("--machine", sim_args.machine, "machine file for a G-code PROGRAM (.ngc .nc .gcode .g .tap)");
  sim->add_flag("--realtime", sim_args.realtime, "pace the ticks on the host clock and report the tick jitter");

  CLI::App* stream = app.add_subcommand("stream", "stream a plan.bin through the core: DIR/setpoints.csv, summary.json");
  stream->add_option("plan", stream_plan, "plan.bin written by `glidepath plan`")->required();
  stream->add_option("-o,--output", stream_out, "output directory")->required();

  CLI::App* length = app.add_subcommand("length", "print each move's arc length (JSON)");
  length->add_option("scenario", length_file, "scenario JSON file")->required();

  CLI::App* compare = app.add_subcommand("compare", "compare the arc-length methods on SCENARIO's paths");
  compare->add_option("scenario", compare_file, "scenario JSON file")->required();
  compare->add_flag("--json", compare_json, "print JSON instead of a table");

  cli::RunArgs run_args;
  double run_hz = 0;
  CLI::App* run = app.add_subcommand("run", "plan SCENARIO and run it in real time on the fakes or real drives");
  run->add_option("scenario", run_args.scenario, "scenario JSON file")->required();
  run->add_option("--driver", run_args.driver, "sim (the fakes, the default), modbus:MAPFILE or gpio:MAPFILE");
  CLI::Option* run_hz_option = run->add_option("--tick-hz", run_hz, "override the scenario's tick_hz");
  run->add_option("--machine", run_args.machine, "machine file for a G-code PROGRAM (.ngc .nc .gcode .g .tap)");

  std::string import_program, import_machine;
  CLI::App* import = app.add_subcommand("import", "print the scenario JSON equivalent to a G-code PROGRAM on MACHINE");
  import->add_option("program", import_program, "G-code program (.ngc .nc .gcode .g .tap)")->required();
  import->add_option("--machine", import_machine, "machine file: a scenario without moves")->required();

  CLI::App* demo = app.add_subcommand("demo", "simulate the camera-slider example and say where the outputs are");
  demo->add_option("-o,--output", demo_out, "output directory (default: ./glidepath-demo)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "glidepath: error: %s\n", e.what());
    return kBadInput;
  }
  try {
    if (*plan_hz_option) plan_args.tick_hz = CheckTickHz(plan_hz, "--tick-hz", "");
    if (*sim_hz_option) sim_args.tick_hz = CheckTickHz(sim_hz, "--tick-hz", "");
    if (*run_hz_option) run_args.tick_hz = CheckTickHz(run_hz, "--tick-hz", "");
    if (*plan) return cli::RunPlan(plan_args);
    if (*sim) return cli::RunSim(sim_args);
    if (*stream) return cli::RunStream(stream_plan, stream_out);
    if (*length) return cli::RunLength(length_file);
    if (*compare) return cli::RunCompare(compare_file, compare_json);
    if (*demo) return cli::RunDemo(demo_out);
    if (*run) return cli::RunRun(run_args);
    if (*import) return cli::RunImport(import_program, import_machine);
  } catch (const glidepath::InputError& e) {  // scenario, plan blob, flag, driver map, missing chip
    std::fprintf(stderr, "glidepath: error: %s\n", e.what());
    return kBadInput;
  }
  return kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glidepath: internal error: %s\n", e.what());
    return 1;
  }
}
