// The subcommands: read, plan, certify, write through OutputDir, print a short summary.
#include "commands.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>

#include "glidepath/common/input_error.h"
#include "glidepath/common/input_file.h"
#include "glidepath/host/arclength/reports.h"
#include "glidepath/host/certifier/certifier.h"
#include "glidepath/host/output/output_dir.h"
#include "glidepath/host/output/plan_reports.h"
#include "glidepath/host/output/plot_recorder.h"
#include "glidepath/host/output/setpoints_csv.h"
#include "glidepath/host/output/sim_outputs.h"
#include "glidepath/host/planner/plan_chunks.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/planner/stream_tick_source.h"
#include "glidepath/host/run/stop_signals.h"
#include "glidepath/host/scenario/scenario.h"
#include "load_scenario.h"
#include "plan_temp_file.h"
#include "shaper_command.h"
#include "sim_setup.h"

namespace glidepath::host::cli {

namespace {

void PrintSummary(const Program& program) {
  const Certification& c = program.certification;
  std::printf(
      "%zu %s, %zu axes, %llu ticks at %u Hz (%.6g s); plan %zu bytes; certified: max deviation "
      "%.4f counts (bound %.4f)\n",
      program.move_count, program.move_count == 1 ? "move" : "moves", program.axis_count(),
      static_cast<unsigned long long>(program.last_tick + 1), program.tick_hz, program.duration_s(),
      static_cast<std::size_t>(program.plan_bytes), c.max_deviation_counts, c.bound_counts);
  for (const std::string& note : program.notes) std::printf("note: %s\n", note.c_str());
}

PlanOptions Options(const PlanArgs& args) {
  PlanOptions options;
  options.tick_hz = args.tick_hz;
  return options;
}

// plan.bin as the planner makes it, into its temporary in `out`; the header rewritten at the end.
class PlanFileSink final : public PlanBytesSink {
 public:
  explicit PlanFileSink(OutputDir& out) : out_(out), file_(out.Open("plan.bin")) {}
  void Append(const uint8_t* data, std::size_t size) override {
    file_.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  void RewriteHeader(const std::vector<uint8_t>& header) override {
    out_.RewriteAt("plan.bin", 0, header);
  }

 private:
  OutputDir& out_;
  std::ostream& file_;
};

// A stop signal while a command plans: the run ends after the move being planned.
struct PlanInterrupted {
  int signal = 0;
};

// Ends the planning (PlanInterrupted) once a stop signal has come.
void ThrowIfSignalled(const SignalCounter& signals) {
  if (signals.count.load() > 0) throw PlanInterrupted{signals.first.load()};
}

// The line and exit status of a run a signal ended while it planned (nothing written).
int ReportPlanInterrupted(const PlanInterrupted& stop) {
  std::fprintf(stderr, "glidepath: interrupted: %s while planning; nothing written\n",
               SignalName(stop.signal).c_str());
  return 128 + stop.signal;
}

std::vector<Path> Paths(const Scenario& scenario) {
  std::vector<Path> paths;
  for (const MoveSpec& move : scenario.moves) paths.push_back(*move.path);
  return paths;
}

// "wrote A, B, C" for the files of `names` that `out` holds.
void PrintWrote(const OutputDir& out, const OutputChoice& choice,
                std::initializer_list<const char*> files) {
  std::string line;
  for (const char* file : files) {
    const std::string name = file;
    if (!choice.Wants(name.substr(0, name.find('.')))) continue;
    line += (line.empty() ? "wrote " : ", ") + out.PathOf(name);
  }
  std::printf("%s\n", line.c_str());
}

}  // namespace

OutputChoice::OutputChoice(const std::string& list, std::initializer_list<const char*> known) {
  std::string names;
  for (const char* name : known) names += std::string(names.empty() ? "" : ", ") + name;
  if (list.empty()) {
    chosen_.assign(known.begin(), known.end());
    return;
  }
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = list.find(',', begin);
    const std::string item =
        list.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    bool valid = false;
    for (const char* name : known) valid = valid || item == name;
    if (!valid)
      throw InputError(
          "--outputs", "",
          "\"" + item + "\" is not an output of this command (the outputs: " + names + ")");
    if (Wants(item)) throw InputError("--outputs", "", "\"" + item + "\" is listed twice");
    chosen_.push_back(item);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
}

bool OutputChoice::Wants(const std::string& name) const {
  for (const std::string& chosen : chosen_) {
    if (chosen == name) return true;
  }
  return false;
}

int RunPlan(const PlanArgs& args) {
  // A signal ends the run between moves; the temporaries (and DIR, if the run made it) go with
  // `out` (exit 130, 143), as plain `sim`'s. plan.bin is written move by move, each move's
  // report.json row to a temporary; then plan.h from plan.bin and report.json around the rows.
  const SignalCounter& signals = InstallStopSignals();
  std::optional<OutputDir> out;
  std::optional<PlanFileSink> plan_bin;
  PlanReportRows rows;
  std::optional<Program> program;
  try {
    program = PlanAsItGoes(args.scenario, args.machine, args.tick_hz, [&](const Scenario&) {
      out.emplace(args.out_dir);
      plan_bin.emplace(*out);
      PlanOptions options = Options(args);
      options.plan_sink = &*plan_bin;
      options.on_move = [&rows, &signals](const Program& planned, const PlannedMove& move) {
        rows.Add(planned, move);
        ThrowIfSignalled(signals);
      };
      return options;
    });
    ThrowIfSignalled(signals);
  } catch (const PlanInterrupted& stop) {
    plan_bin.reset();
    out.reset();
    return ReportPlanInterrupted(stop);
  }
  PlanCHeaderWriter plan_h(out->Open("plan.h"), program->plan_bytes, "glidepath_plan");
  out->ReadBack("plan.bin",
                [&plan_h](const uint8_t* data, std::size_t size) { plan_h.Bytes(data, size); });
  plan_h.Finish();
  rows.Write(out->Open("report.json"), *program);
  out->Commit();
  PrintSummary(*program);
  std::printf("wrote %s, %s, %s\n", out->PathOf("plan.bin").c_str(), out->PathOf("plan.h").c_str(),
              out->PathOf("report.json").c_str());
  return 0;
}

namespace {

// `sim`'s planning: plan.bin to `plan_bin` and certified as `plan` does it, the setpoints (when
// wanted) riding on the certification, each move's summary row and speed-panel points kept.
struct SimPlanning {
  std::optional<OutputDir> out;
  std::optional<Scenario> machine;  // the program's, for the fakes' settings
  std::optional<SetpointsCsvWriter> csv;
  SimSummaryRows summary;
  PathSpeedRecorder path_speed;
};

Program PlanForSim(const PlanArgs& args, const OutputChoice& choice, const SignalCounter& signals,
                   PlanTempFile& plan_bin, SimPlanning& planning) {
  return PlanAsItGoes(args.scenario, args.machine, args.tick_hz, [&](const Scenario& head) {
    planning.machine = MachineOf(head);
    planning.out.emplace(args.out_dir);
    PlanOptions options = Options(args);
    if (choice.Wants("setpoints")) {
      planning.csv.emplace(planning.out->Open("setpoints.csv"), AxisNames(head),
                           options.tick_hz.value_or(head.tick_hz));
      options.observer = &*planning.csv;
    }
    options.plan_sink = &plan_bin;
    options.on_move = [&planning, &signals](const Program& program, const PlannedMove& move) {
      planning.summary.Add(program, move);
      planning.path_speed.Add(PathSpeedOf(program, move));
      ThrowIfSignalled(signals);
    };
    return options;
  });
}

}  // namespace

int RunSim(const PlanArgs& args) {
  const OutputChoice choice(args.outputs, {"setpoints", "summary", "trace", "plot", "plan"});
  // A signal while planning ends the command (nothing has moved yet); then, under --realtime,
  // the loop stops the fakes under control, and in virtual time it ends the run. Either way the
  // uncommitted temporaries go with `out` (exit 130, 143).
  const SignalCounter& signals = InstallStopSignals();
  PlanTempFile plan_bin(args.scenario + " (plan)");
  SimPlanning planning;
  std::optional<Program> planned;
  try {
    planned = PlanForSim(args, choice, signals, plan_bin, planning);
  } catch (const PlanInterrupted& stop) {
    planning.csv.reset();
    planning.out.reset();
    return ReportPlanInterrupted(stop);
  }
  Program& program = *planned;
  OutputDir& out = *planning.out;
  if (planning.csv) planning.csv->Finish();

  // The plan through the fake machine, streamed from plan.bin's temporary: its "sim" settings
  // and scripted "faults" are read (and refused, with nothing written) before anything runs.
  SimSetup sim = ReadSimSetup(*planning.machine, program);
  sim.program.path_speed = planning.path_speed.Points();
  PlanFileSource plan_source(plan_bin);
  Stream stream(plan_source, args.scenario);
  StreamTickSource source(stream);
  SimRunSettings settings;
  settings.title = "glidepath sim: " + std::filesystem::path(args.scenario).filename().string();
  settings.realtime = args.realtime;
  settings.trace = choice.Wants("trace");
  settings.trace_every = args.trace_every;
  settings.plot = choice.Wants("plot");
  settings.signals = &signals;
  settings.max_late_ns = static_cast<int64_t>(args.max_late_ms) * 1000000;
  const SimRunResult result =
      RunSimulationToDir(sim.program, sim.plants, sim.faults, source, settings, out);
  if (result.report.outcome == SimOutcome::kInterrupted) return ReportRunEnd(result.report);

  if (choice.Wants("summary")) {
    nlohmann::json sim_json = SimResultJson(sim.program, sim.plants, result);
    sim_json["streamed_fnv1a64"] = result.report.streamed_fnv1a64;
    sim_json["streamed_ticks"] = result.report.streamed_ticks;
    planning.summary.Write(out.Open("summary.json"), program, sim_json);
  }
  if (choice.Wants("plan")) plan_bin.CopyTo(out.Open("plan.bin"));
  out.Commit();
  PrintSummary(program);
  std::printf("stream_fnv1a64 %s\n%s", program.certification.stream_fnv1a64.c_str(),
              SimResultText(sim.program, sim.plants, result).c_str());
  PrintWrote(out, choice, {"setpoints.csv", "summary.json", "trace.csv", "plot.svg", "plan.bin"});
  // The exit status is `run`'s: a scripted e-stop or limit is 3, a failed drive 4, and the
  // cause and position go to stderr too; the outputs show what happened either way.
  return result.report.outcome == SimOutcome::kCompleted ? 0 : ReportRunEnd(result.report);
}

int RunStream(const std::string& plan_file, const std::string& out_dir,
              const std::string& outputs) {
  const OutputChoice choice(outputs, {"setpoints", "summary"});
  InputFileRules rules;
  rules.max_bytes = kMaxPlanInputBytes;
  rules.stdin_dash = true;
  const std::string bytes = ReadInputFile(plan_file, rules);
  std::vector<uint8_t> blob(bytes.begin(), bytes.end());
  Stream stream(std::move(blob), plan_file);
  OutputDir out(out_dir);
  std::vector<std::string> names;
  for (uint32_t a = 0; a < stream.axis_count(); ++a) names.push_back("axis" + std::to_string(a));
  std::optional<SetpointsCsvWriter> csv;
  if (choice.Wants("setpoints")) csv.emplace(out.Open("setpoints.csv"), names, stream.tick_hz());
  Fnv1a64 hash;
  std::vector<AxisSetpoint> setpoints;
  int32_t row[kMaxPlanAxes];
  while (!stream.done()) {
    const TickInfo info = stream.Tick(setpoints);
    for (uint32_t a = 0; a < stream.axis_count(); ++a) {
      row[a] = setpoints[a].position;
      hash.UpdateInt32(row[a]);
    }
    if (csv) csv->Row(info.tick, row);
  }
  if (csv) csv->Finish();
  const nlohmann::json summary = {
      {"ticks", stream.last_tick() + 1},
      {"duration_s", static_cast<double>(stream.last_tick()) / stream.tick_hz()},
      {"tick_hz", stream.tick_hz()},
      {"stream_fnv1a64", hash.Hex()}};
  if (choice.Wants("summary")) out.WriteFile("summary.json", summary.dump(2) + "\n");
  out.Commit();
  std::printf("%llu ticks; stream_fnv1a64 %s\n",
              static_cast<unsigned long long>(stream.last_tick() + 1), hash.Hex().c_str());
  PrintWrote(out, choice, {"setpoints.csv", "summary.json"});
  return 0;
}

int RunChunk(const std::string& plan_file, const std::string& out_dir, uint32_t chunk_bytes) {
  InputFileRules rules;
  rules.max_bytes = kMaxPlanInputBytes;
  rules.stdin_dash = true;
  const std::string bytes = ReadInputFile(plan_file, rules);
  std::vector<uint8_t> blob(bytes.begin(), bytes.end());
  const Stream validated(blob, plan_file);  // a bad blob is refused here, naming its part
  const std::vector<uint8_t> chunks = ChunkPlan(blob, chunk_bytes);
  OutputDir out(out_dir);
  out.WriteFile("plan.chunks", std::string(chunks.begin(), chunks.end()));
  out.Commit();
  const size_t count = (blob.size() + chunk_bytes - 1) / chunk_bytes;
  std::printf("%zu plan bytes in %zu chunks of up to %u bytes: %zu bytes\n", blob.size(), count,
              chunk_bytes, chunks.size());
  std::printf("wrote %s\n", out.PathOf("plan.chunks").c_str());
  return 0;
}

int RunLength(const std::string& scenario_file) {
  const Scenario scenario = ReadScenarioFile(scenario_file);
  std::printf("%s\n", LengthReport(Paths(scenario)).dump(2).c_str());
  return 0;
}

int RunCompare(const std::string& scenario_file, bool json) {
  const Scenario scenario = ReadScenarioFile(scenario_file);
  CompareOptions options;
  for (const AxisSpec& axis : scenario.axes)
    options.counts_per_unit.push_back(axis.counts_per_unit);
  options.tolerance_counts = scenario.tolerance_counts;
  const std::vector<Path> paths = Paths(scenario);
  std::optional<CompareReport> report;
  try {
    report = RunCompare(paths, options);
  } catch (const std::runtime_error& e) {
    // A path some method cannot measure (QAGS's roundoff, a curve beyond the core's range, a
    // table that cannot meet the tolerance) is the input's problem: name the first such move.
    for (std::size_t i = 0; i < paths.size(); ++i) {
      try {
        RunCompare({paths[i]}, options);
      } catch (const std::runtime_error& move_error) {
        throw InputError(scenario_file, scenario.moves[i].pointer + "/path",
                         std::string("cannot compare the arc-length methods on this path: ") +
                             move_error.what());
      }
    }
    throw InputError(scenario_file, "/moves",
                     std::string("cannot compare the arc-length methods: ") + e.what());
  }
  if (json) {
    std::printf("%s\n", CompareReportJson(*report).dump(2).c_str());
  } else {
    std::printf("%s", CompareReportText(*report).c_str());
  }
  return 0;
}

namespace {

int DemoOne(const std::string& example, const std::string& out_dir) {
  const std::string scenario = std::string(GLIDEPATH_EXAMPLES_DIR) + "/" + example;
  std::printf("glidepath demo: simulating %s\n", scenario.c_str());
  PlanArgs args;
  args.scenario = scenario;
  args.out_dir = out_dir;
  const int status = RunSim(args);
  std::printf("outputs in %s; the plot: %s\n", std::filesystem::absolute(out_dir).string().c_str(),
              (std::filesystem::absolute(out_dir) / "plot.svg").string().c_str());
  return status;
}

// The slide's ringing before and after: every shaper tried at its resonance (`glidepath shaper`).
int DemoShapers(const std::string& example, const std::string& axis) {
  ShaperArgs args;
  args.scenario = std::string(GLIDEPATH_EXAMPLES_DIR) + "/" + example;
  args.axis = axis;
  std::printf(
      "glidepath demo: the %s's ringing unshaped (none) and under each shaper; the example uses "
      "mzv\n",
      axis.c_str());
  return RunShaper(args);
}

}  // namespace

// The move-shoot-move slider (its ringing with and without shapers), then the same slider
// keyframed (in DIR/keyframes), then a gantry at the fastest feed its axes allow (DIR/gantry).
int RunDemo(const std::string& out_dir) {
  int status = DemoOne("camera_slider.json", out_dir);
  if (status == 0) status = DemoShapers("camera_slider.json", "slide");
  if (status == 0)
    status = DemoOne("camera_slider_keyframes.json",
                     (std::filesystem::path(out_dir) / "keyframes").string());
  if (status == 0)
    status =
        DemoOne("gantry_optimal_blend.json", (std::filesystem::path(out_dir) / "gantry").string());
  return status;
}

}  // namespace glidepath::host::cli
