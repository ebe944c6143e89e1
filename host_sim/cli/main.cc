// glidepath: the command line. Bad input prints "glidepath: error: FILE: /pointer: message", exit 2.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "commands.h"
#include "glidepath/common/input_error.h"
#include "glidepath/common/input_file.h"
#include "glidepath/host/planner/plan_chunks.h"
#include "glidepath/host/scenario/scenario.h"
#include "load_scenario.h"
#include "run_command.h"
#include "shaper_command.h"

namespace {

constexpr int kBadInput = 2;

void PrintError(const std::string& where, const std::string& message) {
  std::fprintf(stderr, "glidepath: error: %s: %s\n", glidepath::EscapeControlCharacters(where).c_str(),
               glidepath::EscapeControlCharacters(message).c_str());
}

// A whole-number flag: decimal digits only (CLI11 would read "0x3e8" or "1e3" as 1000).
uint32_t WholeNumberFlag(const std::string& text, const char* flag, uint32_t min, uint32_t max) {
  const bool digits = !text.empty() && text.size() <= 10 && text.find_first_not_of("0123456789") == std::string::npos;
  const unsigned long long value = digits ? std::stoull(text) : 0;
  if (!digits || value < min || value > max) {
    throw glidepath::InputError(flag, "", "\"" + text + "\" is not a whole number from " + std::to_string(min) +
                                              " to " + std::to_string(max) + " (decimal digits only)");
  }
  return static_cast<uint32_t>(value);
}

// A tick rate flag: the scenario's own range, in decimal digits.
uint32_t TickHzFlag(const std::string& text) {
  using glidepath::host::kMaxTickHz;
  using glidepath::host::kMinTickHz;
  return WholeNumberFlag(text, "--tick-hz", kMinTickHz, kMaxTickHz);
}

// The lateness bound in milliseconds, in decimal digits like --tick-hz (0: off; every value of
// its uint32 accepted, but no "0x10", "+5" or "1e1").
uint32_t MaxLateMsFlag(const std::string& text) {
  return WholeNumberFlag(text, "--max-late-ms", 0, UINT32_MAX);
}

// The subcommand a parse error belongs to, for the error line: "glidepath sim" says "sim".
std::string ParsedCommand(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) return sub->get_name();
  return "glidepath";
}

// An unknown first word, named with the commands there are (CLI11 would only say that a
// subcommand is required). Returns true when it printed the error.
bool RefuseUnknownCommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  std::string known;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == argv[1]) return false;
    known += (known.empty() ? "" : ", ") + sub->get_name();
  }
  PrintError(argv[1], "unknown command (the commands: " + known + "; see glidepath --help)");
  return true;
}

int Main(int argc, char** argv) {
  using namespace glidepath::host;
  // Everything a command prints reaches stdout at the end, where CheckStdout sees any failure.
  if (!isatty(STDOUT_FILENO)) std::setvbuf(stdout, nullptr, _IOFBF, 1 << 20);
  CLI::App app{"glidepath: fixed-point trajectories, planned, certified and streamed"};
  app.require_subcommand(1);
  cli::PlanArgs plan_args, sim_args;
  std::string plan_hz, sim_hz;
  std::string stream_plan, stream_out, stream_outputs, length_file, compare_file, demo_out = "glidepath-demo";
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
  sim->add_option("--outputs", sim_args.outputs, "the files to write, e.g. summary,plot (default: setpoints,summary,trace,plot,plan)");
  std::string trace_every;
  CLI::Option* trace_every_option = sim->add_option("--trace-every", trace_every, "write every N-th tick to trace.csv (and every change of state)");
  std::string sim_late;
  CLI::Option* sim_late_option = sim->add_option(
      "--max-late-ms", sim_late,
      "with --realtime: a tick this late stops the run under control, exit 5 (default 20; 0: off)");

  CLI::App* stream = app.add_subcommand("stream", "stream a plan.bin through the core: DIR/setpoints.csv, summary.json");
  stream->add_option("plan", stream_plan, "plan.bin written by `glidepath plan`")->required();
  stream->add_option("-o,--output", stream_out, "output directory")->required();
  stream->add_option("--outputs", stream_outputs, "the files to write (default: setpoints,summary)");

  std::string chunk_plan, chunk_out, chunk_bytes;
  CLI::App* chunk = app.add_subcommand(
      "chunk", "cut a plan.bin into checked chunks for a firmware's link: DIR/plan.chunks");
  chunk->add_option("plan", chunk_plan, "plan.bin written by `glidepath plan`")->required();
  chunk->add_option("-o,--output", chunk_out, "output directory")->required();
  CLI::Option* chunk_bytes_option = chunk->add_option(
      "--chunk-bytes", chunk_bytes, "plan bytes per chunk, 1 to 65535 (default 256)");

  CLI::App* length = app.add_subcommand("length", "print each move's arc length (JSON)");
  length->add_option("scenario", length_file, "scenario JSON file")->required();

  CLI::App* compare = app.add_subcommand("compare", "compare the arc-length methods on SCENARIO's paths");
  compare->add_option("scenario", compare_file, "scenario JSON file")->required();
  compare->add_flag("--json", compare_json, "print JSON instead of a table");

  cli::RunArgs run_args;
  std::string run_hz;
  CLI::App* run = app.add_subcommand("run", "plan SCENARIO and run it in real time on the fakes or real drives");
  run->add_option("scenario", run_args.scenario, "scenario JSON file")->required();
  run->add_option("--driver", run_args.driver, "sim (the fakes, the default), modbus:MAPFILE or gpio:MAPFILE");
  CLI::Option* run_hz_option = run->add_option("--tick-hz", run_hz, "override the scenario's tick_hz");
  std::string run_late;
  CLI::Option* run_late_option =
      run->add_option("--max-late-ms", run_late,
                      "a tick this late stops the run under control, exit 5 (default 20; 0: off)");

  run->add_option("--machine", run_args.machine, "machine file for a G-code PROGRAM (.ngc .nc .gcode .g .tap)");

  std::string import_program, import_machine;
  CLI::App* import = app.add_subcommand("import", "print the scenario JSON equivalent to a G-code PROGRAM on MACHINE");
  import->add_option("program", import_program, "G-code program (.ngc .nc .gcode .g .tap)")->required();
  import->add_option("--machine", import_machine, "machine file: a scenario without moves")->required();

  cli::ShaperArgs shaper_args;
  std::string shaper_hz;
  CLI::App* shaper = app.add_subcommand("shaper", "try every input shaper on AXIS at its sim resonance: residual vibration, added time, peak acceleration");
  shaper->add_option("scenario", shaper_args.scenario, "scenario JSON, or a G-code program with --machine")->required();
  shaper->add_option("--axis", shaper_args.axis, "the axis to shape (its sim.axes.NAME.resonance is the mode)")->required();
  shaper->add_option("--machine", shaper_args.machine, "machine file for a G-code PROGRAM (.ngc .nc .gcode .g .tap)");
  CLI::Option* shaper_hz_option = shaper->add_option("--tick-hz", shaper_hz, "override the scenario's tick_hz");
  shaper->add_flag("--json", shaper_args.json, "print the table as JSON");

  CLI::App* demo = app.add_subcommand("demo", "simulate the camera slider (moves, then keyframes) and the blended gantry; say where the outputs are");
  demo->add_option("-o,--output", demo_out, "output directory (default: ./glidepath-demo)");

  // A flag takes no value ("--realtime=2" is refused, not read as true).
  for (CLI::App* sub : app.get_subcommands({})) {
    for (CLI::Option* option : sub->get_options()) option->disable_flag_override();
  }
  if (RefuseUnknownCommand(app, argc, argv)) return kBadInput;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string command = ParsedCommand(app);
    const std::string help = " (see glidepath " + (command == "glidepath" ? "" : command + " ") + "--help)";
    // CLI11 says "realtime was given a disallowed flag override": name the flag as typed.
    const std::string what = e.what(), override_suffix = " was given a disallowed flag override";
    if (what.size() > override_suffix.size() &&
        what.compare(what.size() - override_suffix.size(), override_suffix.size(), override_suffix) == 0) {
      PrintError("--" + what.substr(0, what.size() - override_suffix.size()), "a flag takes no value" + help);
    } else {
      PrintError(command, what + help);
    }
    return kBadInput;
  }
  try {
    if (*plan_hz_option) plan_args.tick_hz = TickHzFlag(plan_hz);
    if (*sim_hz_option) sim_args.tick_hz = TickHzFlag(sim_hz);
    if (*run_hz_option) run_args.tick_hz = TickHzFlag(run_hz);
    if (*shaper_hz_option) shaper_args.tick_hz = TickHzFlag(shaper_hz);
    if (*sim_late_option) sim_args.max_late_ms = MaxLateMsFlag(sim_late);
    if (*run_late_option) run_args.max_late_ms = MaxLateMsFlag(run_late);
    if (*trace_every_option) sim_args.trace_every = WholeNumberFlag(trace_every, "--trace-every", 1, 1000000000);
    if (*plan) return cli::RunPlan(plan_args);
    if (*sim) return cli::RunSim(sim_args);
    if (*stream) return cli::RunStream(stream_plan, stream_out, stream_outputs);
    if (*chunk) {
      const uint32_t payload = *chunk_bytes_option
                                   ? WholeNumberFlag(chunk_bytes, "--chunk-bytes", 1, 65535)
                                   : static_cast<uint32_t>(kDefaultChunkPayload);
      return cli::RunChunk(chunk_plan, chunk_out, payload);
    }
    if (*length) return cli::RunLength(length_file);
    if (*compare) return cli::RunCompare(compare_file, compare_json);
    if (*demo) return cli::RunDemo(demo_out);
    if (*run) return cli::RunRun(run_args);
    if (*import) return cli::RunImport(import_program, import_machine);
    if (*shaper) return cli::RunShaper(shaper_args);
  } catch (const glidepath::InputError& e) {  // scenario, plan blob, flag, driver map, missing chip
    std::fprintf(stderr, "glidepath: error: %s\n", e.what());
    return kBadInput;
  }
  return kBadInput;
}

// Whatever a command printed must have reached stdout: a full disk or a closed pipe behind it
// ("glidepath length > /dev/full") is an error, not a silent success.
int CheckStdout(int status) {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (flushed && !std::ferror(stdout)) return status;
  PrintError("<stdout>", std::string("cannot write: ") + std::strerror(error != 0 ? error : EIO));
  return status == 0 ? kBadInput : status;
}

}  // namespace

int main(int argc, char** argv) {
  // A file past the size limit (ulimit -f) is a write error with a message (EFBIG), not a kill.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return CheckStdout(Main(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glidepath: internal error: %s\n", e.what());
    return 1;
  }
}
