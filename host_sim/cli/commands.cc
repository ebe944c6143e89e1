// The subcommands: read, plan, certify, write through OutputDir, print a short summary.
#include "commands.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "glidepath/host/arclength/reports.h"
#include "glidepath/host/certifier/certifier.h"
#include "glidepath/host/output/output_dir.h"
#include "glidepath/host/output/plan_reports.h"
#include "glidepath/host/output/setpoints_csv.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/planner/stream_tick_source.h"
#include "glidepath/host/output/sim_outputs.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/drivers/input_error.h"
#include "load_scenario.h"
#include "sim_setup.h"

namespace glidepath::host::cli {

namespace {

void PrintSummary(const Program& program) {
  const Certification& c = program.certification;
  std::printf("%zu moves, %zu axes, %llu ticks at %u Hz (%.6g s); plan %zu bytes; certified: max deviation %.4f counts (bound %.4f)\n",
              program.moves.size(), program.axis_count(), static_cast<unsigned long long>(program.last_tick + 1),
              program.tick_hz, program.duration_s(), program.blob.size(), c.max_deviation_counts, c.bound_counts);
  for (const std::string& note : program.notes) std::printf("note: %s\n", note.c_str());
}

PlanOptions Options(const PlanArgs& args) {
  PlanOptions options;
  options.tick_hz = args.tick_hz;
  return options;
}

void WritePlanFiles(OutputDir& out, const Program& program) {
  out.WriteFile("plan.bin", std::string(program.blob.begin(), program.blob.end()));
  out.WriteFile("plan.h", PlanAsCHeader(program.blob, "glidepath_plan"));
  out.WriteFile("report.json", PlanReportJson(program).dump(2) + "\n");
}

std::vector<Path> Paths(const Scenario& scenario) {
  std::vector<Path> paths;
  for (const MoveSpec& move : scenario.moves) paths.push_back(*move.path);
  return paths;
}

}  // namespace

int RunPlan(const PlanArgs& args) {
  std::vector<std::string> notes;
  const Scenario scenario = LoadScenario(args.scenario, args.machine, args.tick_hz, &notes);
  Program program = PlanScenario(scenario, Options(args));
  program.notes.insert(program.notes.begin(), notes.begin(), notes.end());
  OutputDir out(args.out_dir);
  WritePlanFiles(out, program);
  out.Commit();
  PrintSummary(program);
  std::printf("wrote %s, %s, %s\n", out.PathOf("plan.bin").c_str(), out.PathOf("plan.h").c_str(),
              out.PathOf("report.json").c_str());
  return 0;
}

int RunSim(const PlanArgs& args) {
  std::vector<std::string> notes;
  const Scenario scenario = LoadScenario(args.scenario, args.machine, args.tick_hz, &notes);
  OutputDir out(args.out_dir);
  PlanOptions options = Options(args);
  SetpointsCsvWriter csv(out.Open("setpoints.csv"), AxisNames(scenario), options.tick_hz.value_or(scenario.tick_hz));
  options.observer = &csv;
  Program program = PlanScenario(scenario, options);
  program.notes.insert(program.notes.begin(), notes.begin(), notes.end());
  csv.Finish();

  // The plan through the fake machine: its "sim" settings and scripted "faults" are read (and
  // refused, with nothing written) before anything runs.
  const SimSetup sim = ReadSimSetup(scenario, program);
  Stream stream(program.blob, args.scenario);
  StreamTickSource source(stream);
  SimRunSettings settings;
  settings.title = "glidepath sim: " + std::filesystem::path(args.scenario).filename().string();
  settings.realtime = args.realtime;
  const SimRunResult result = RunSimulationToDir(sim.program, sim.plants, sim.faults, source, settings, out);

  nlohmann::json summary = SimSummaryJson(program);
  summary["sim"] = SimResultJson(sim.program, sim.plants, result);
  summary["sim"]["streamed_fnv1a64"] = source.streamed_fnv1a64();
  out.WriteFile("summary.json", summary.dump(2) + "\n");
  out.WriteFile("plan.bin", std::string(program.blob.begin(), program.blob.end()));
  out.Commit();
  PrintSummary(program);
  std::printf("stream_fnv1a64 %s\n%s", program.certification.stream_fnv1a64.c_str(),
              SimResultText(sim.program, sim.plants, result).c_str());
  std::printf("wrote %s, %s, %s, %s\n", out.PathOf("setpoints.csv").c_str(), out.PathOf("summary.json").c_str(),
              out.PathOf("trace.csv").c_str(), out.PathOf("plot.svg").c_str());
  // The exit status is `run`'s: a scripted e-stop or limit is 3, a failed drive 4, and the
  // cause and position go to stderr too; the outputs show what happened either way.
  const int code = SimExitCode(result.report.outcome);
  return code == 0 ? 0 : ReportRunEnd(code, result.report.message);
}

int RunStream(const std::string& plan_file, const std::string& out_dir) {
  std::ifstream in(plan_file, std::ios::binary);
  if (!in) throw InputError(plan_file, "", "cannot open");
  std::vector<uint8_t> blob((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Stream stream(std::move(blob), plan_file);
  OutputDir out(out_dir);
  std::vector<std::string> names;
  for (uint32_t a = 0; a < stream.axis_count(); ++a) names.push_back("axis" + std::to_string(a));
  SetpointsCsvWriter csv(out.Open("setpoints.csv"), names, stream.tick_hz());
  Fnv1a64 hash;
  std::vector<AxisSetpoint> setpoints;
  int32_t row[kMaxPlanAxes];
  while (!stream.done()) {
    const TickInfo info = stream.Tick(setpoints);
    for (uint32_t a = 0; a < stream.axis_count(); ++a) {
      row[a] = setpoints[a].position;
      hash.UpdateInt32(row[a]);
    }
    csv.Row(info.tick, row);
  }
  csv.Finish();
  const nlohmann::json summary = {{"ticks", stream.last_tick() + 1},
                                  {"duration_s", static_cast<double>(stream.last_tick()) / stream.tick_hz()},
                                  {"tick_hz", stream.tick_hz()},
                                  {"stream_fnv1a64", hash.Hex()}};
  out.WriteFile("summary.json", summary.dump(2) + "\n");
  out.Commit();
  std::printf("%llu ticks; stream_fnv1a64 %s\nwrote %s, %s\n", static_cast<unsigned long long>(stream.last_tick() + 1),
              hash.Hex().c_str(), out.PathOf("setpoints.csv").c_str(), out.PathOf("summary.json").c_str());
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
  for (const AxisSpec& axis : scenario.axes) options.counts_per_unit.push_back(axis.counts_per_unit);
  options.tolerance_counts = scenario.tolerance_counts;
  const CompareReport report = RunCompare(Paths(scenario), options);
  if (json) {
    std::printf("%s\n", CompareReportJson(report).dump(2).c_str());
  } else {
    std::printf("%s", CompareReportText(report).c_str());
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

}  // namespace

// The move-shoot-move slider, then the same slider keyframed (in DIR/keyframes).
int RunDemo(const std::string& out_dir) {
  const int status = DemoOne("camera_slider.json", out_dir);
  if (status != 0) return status;
  return DemoOne("camera_slider_keyframes.json", (std::filesystem::path(out_dir) / "keyframes").string());
}

}  // namespace glidepath::host::cli
