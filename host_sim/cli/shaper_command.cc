// `glidepath shaper`: plan and simulate each candidate shaper, then print the table a user picks
// from.
#include "shaper_command.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"
#include "glidepath/host/planner/shaped_program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/planner/stream_tick_source.h"
#include "glidepath/host/shaping/shaper.h"
#include "glidepath/host/sim/simulation.h"
#include "load_scenario.h"
#include "sim_setup.h"

namespace glidepath::host::cli {

namespace {

// One row of the table: the candidate on the chosen axis (nullopt: unshaped) and what it gave.
struct ShaperTrial {
  std::optional<ShaperSpec> shaper;
  std::string refused;           // the planner's message when it refused the candidate
  double residual = 0;           // the axis's residual vibration, units
  double added_duration_s = 0;   // T_n of the axis's shaper
  double peak_acceleration = 0;  // of the axis's (shaped) reference, units/s^2
  double duration_s = 0;         // the whole program
};

size_t AxisIndex(const Scenario& scenario, const std::string& name) {
  std::string names;
  for (size_t a = 0; a < scenario.axes.size(); ++a) {
    if (scenario.axes[a].name == name) return a;
    names += (names.empty() ? "" : ", ") + scenario.axes[a].name;
  }
  throw InputError("--axis", "", "no axis is named \"" + name + "\" (the axes: " + names + ")");
}

// The planned program simulated on the fakes (in virtual time): the axis's residual vibration,
// T_n and peak acceleration, and the program's duration.
ShaperTrial Measure(const Scenario& scenario, const Program& program, const SimSetup& sim,
                    size_t axis) {
  ShaperTrial trial;
  Stream stream(program.blob, scenario.file);
  StreamTickSource source(stream);
  const SimReport report = SimulateOnFakes(sim.program, sim.plants, source);
  trial.residual = ResidualVibration(sim.program, report, axis).value_or(0);
  trial.duration_s = program.duration_s();
  for (const auto& move : program.moves) {
    trial.peak_acceleration = std::max(trial.peak_acceleration, move.max_acceleration.at(axis));
  }
  if (!program.shaping.empty()) trial.added_duration_s = program.shaping.at(axis).added_duration_s;
  return trial;
}

// The scenario planned with `candidate` on the axis (the other axes' shapers as given), measured;
// a refusal by the planner is the row's answer, not the command's.
ShaperTrial Try(const Scenario& scenario, std::vector<std::optional<ShaperSpec>> shapers,
                size_t axis, const ShaperSpec& candidate, const PlanOptions& options) {
  shapers[axis] = candidate;
  ShaperTrial trial;
  try {
    const Program program = PlanWithShapers(scenario, shapers, options);
    trial = Measure(scenario, program, ReadSimSetup(scenario, program), axis);
  } catch (const InputError& e) {
    trial.refused = e.what();
  }
  trial.shaper = candidate;
  return trial;
}

void PrintTable(const std::vector<ShaperTrial>& trials, const AxisSpec& axis,
                const ResonanceSettings& mode) {
  std::printf("glidepath shaper: axis %s, resonance %s Hz, damping %s (sim.axes.%s.resonance)\n",
              axis.name.c_str(), MessageNumber(mode.freq_hz).c_str(),
              MessageNumber(mode.damping).c_str(), axis.name.c_str());
  const std::string unit = axis.unit;
  std::printf("%-9s %14s %9s %10s %16s %12s\n", "shaper", ("residual " + unit).c_str(), "of none",
              "added s", ("peak " + unit + "/s^2").c_str(), "program s");
  const double none = trials.front().residual;
  for (const ShaperTrial& t : trials) {
    const char* name = t.shaper ? ShaperTypeName(t.shaper->type) : "none";
    if (!t.refused.empty()) {
      std::printf("%-9s refused: %s\n", name, t.refused.c_str());
      continue;
    }
    const double share = none > 0 ? 100 * t.residual / none : 0;
    std::printf("%-9s %14.6g %8.1f%% %10.4f %16.6g %12.4f\n", name, t.residual, share,
                t.added_duration_s, t.peak_acceleration, t.duration_s);
  }
}

nlohmann::json TableJson(const std::vector<ShaperTrial>& trials, const AxisSpec& axis,
                         const ResonanceSettings& mode) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ShaperTrial& t : trials) {
    nlohmann::json row = {{"shaper", t.shaper ? ShaperTypeName(t.shaper->type) : "none"}};
    if (!t.refused.empty()) {
      row["refused"] = t.refused;
    } else {
      row["residual_vibration"] = t.residual;
      row["added_duration_s"] = t.added_duration_s;
      row["peak_acceleration"] = t.peak_acceleration;
      row["duration_s"] = t.duration_s;
    }
    rows.push_back(row);
  }
  return {{"axis", axis.name},
          {"unit", axis.unit},
          {"resonance", {{"freq_hz", mode.freq_hz}, {"damping", mode.damping}}},
          {"shapers", rows}};
}

}  // namespace

int RunShaper(const ShaperArgs& args) {
  const Scenario scenario = LoadScenario(args.scenario, args.machine, args.tick_hz);
  const size_t axis = AxisIndex(scenario, args.axis);
  PlanOptions options;
  options.tick_hz = args.tick_hz;
  std::vector<std::optional<ShaperSpec>> shapers = ShapersOf(scenario);
  shapers[axis].reset();
  // The baseline, without a shaper on the axis; its setup names the axis's resonance.
  const Program unshaped = PlanWithShapers(scenario, shapers, options);
  const SimSetup sim = ReadSimSetup(scenario, unshaped);
  const std::optional<ResonanceSettings> mode = sim.plants.axes.at(axis).resonance;
  if (!mode) {
    throw InputError(scenario.file, JsonPointerAppend("/sim/axes", args.axis) + "/resonance",
                     "the shaper comparison simulates the axis's resonance: give it {\"freq_hz\": "
                     "F, \"damping\": Z}");
  }
  std::vector<ShaperTrial> trials = {Measure(scenario, unshaped, sim, axis)};
  for (ShaperType type : kShaperTypes) {
    trials.push_back(
        Try(scenario, shapers, axis, ShaperSpec{type, mode->freq_hz, mode->damping}, options));
  }
  if (args.json) {
    std::printf("%s\n", TableJson(trials, scenario.axes[axis], *mode).dump(2).c_str());
  } else {
    PrintTable(trials, scenario.axes[axis], *mode);
  }
  return 0;
}

}  // namespace glidepath::host::cli
