// SimOutputs: the rig, the clock, the sinks, the files and the summaries of one run.
#include "glidepath/host/output/sim_outputs.h"

#include <cstdio>
#include <optional>

#include "glidepath/common/input_file.h"
#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/output/plot_recorder.h"
#include "glidepath/host/output/plot_svg.h"
#include "glidepath/host/output/sim_figures.h"
#include "glidepath/host/output/trace_csv.h"

namespace glidepath::host {

SimRunResult RunSimulationToDir(const SimProgram& program, const PlantConfig& plants,
                                const std::vector<Fault>& faults, TickSource& source,
                                const SimRunSettings& settings, OutputDir& out) {
  SimRig rig(program, plants);
  std::optional<TraceCsvWriter> trace;
  std::vector<bool> load_columns;
  for (const AxisPlant& plant : plants.axes) load_columns.push_back(plant.resonance.has_value());
  if (settings.trace)
    trace.emplace(out.Open("trace.csv"), program, settings.trace_every, load_columns);
  PlotRecorder recorder(program);
  ProgressLine progress = settings.progress ? ProgressLine::ForStderr(source.program_ticks())
                                            : ProgressLine(stderr, false, 0);
  SimRunOptions options;
  if (trace) options.sinks.push_back(&*trace);
  if (settings.plot) options.sinks.push_back(&recorder);
  options.progress = &progress;
  options.signals = settings.signals;

  SimRunResult result;
  if (settings.realtime) {
    RealtimeClock clock(program.tick_hz, source.program_ticks());
    options.realtime = &clock;
    options.max_late_ns = settings.max_late_ns;
    result.report = RunSimulation(program, faults, source, clock, rig, options);
    result.jitter = clock.Report();
  } else {
    FakeClock clock(program.tick_hz);
    result.report = RunSimulation(program, faults, source, clock, rig, options);
  }
  if (trace) trace->Flush();
  if (settings.plot) out.WriteFile("plot.svg", RenderPlotSvg(settings.title, program, plants, result.report, recorder));
  return result;
}

namespace {

// An axis's resonance and what it left after each move, in the axis's units (null: no tick to
// watch, a move that flowed into the next).
void AddResidualVibration(const SimAxis& axis, const ResonanceSettings& resonance,
                          const AxisRunSummary& s, const SimReport& r, uint32_t tick_hz,
                          nlohmann::json* out) {
  auto units = [&](const std::optional<double>& counts) {
    return counts ? nlohmann::json(*counts / axis.counts_per_unit) : nlohmann::json(nullptr);
  };
  nlohmann::json per_move = nlohmann::json::array();
  for (const std::optional<double>& peak : s.residual_vibration_per_move)
    per_move.push_back(units(peak));
  (*out)["resonance"] = {{"freq_hz", resonance.freq_hz}, {"damping", resonance.damping}};
  (*out)["residual_vibration_per_move"] = per_move;
  (*out)["residual_vibration"] = units(s.residual_vibration);
  (*out)["residual_settle_s"] = static_cast<double>(r.settle_ticks) / tick_hz;
}

}  // namespace

nlohmann::json SimResultJson(const SimProgram& program, const PlantConfig& plants,
                             const SimRunResult& result) {
  const SimReport& r = result.report;
  nlohmann::json j;
  j["outcome"] = SimOutcomeName(r.outcome);
  j["message"] = r.message;
  j["ticks"] = r.ticks;
  j["underrun_ticks"] = r.underrun_ticks;
  j["trigger_pulses"] = r.trigger_pulses;
  nlohmann::json axes = nlohmann::json::object();
  for (size_t i = 0; i < program.axes.size(); ++i) {
    const SimAxis& axis = program.axes[i];
    const AxisRunSummary& s = r.axes[i];
    nlohmann::json a;
    if (plants.axes[i].stepper) {
      a["kind"] = "stepper";
      a["forward_steps"] = s.forward_steps;
      a["backward_steps"] = s.backward_steps;
      a["peak_step_hz"] = s.peak_step_hz;
    } else {
      a["kind"] = "servo";
      a["max_following_error_counts"] = s.max_following_error;
      a["max_following_error"] = s.max_following_error / axis.counts_per_unit;
      a["drive_limit_ticks"] = s.saturated_ticks;
    }
    if (plants.axes[i].resonance)
      AddResidualVibration(axis, *plants.axes[i].resonance, s, r, program.tick_hz, &a);
    axes[axis.name] = a;
  }
  j["axes"] = axes;
  if (r.stop) {
    nlohmann::json stop;
    stop["cause"] = r.stop->cause;
    stop["request_s"] = static_cast<double>(r.stop->request_tick) / program.tick_hz;
    stop["rest_s"] = static_cast<double>(r.stop->rest_tick) / program.tick_hz;
    nlohmann::json stop_axes = nlohmann::json::object();
    for (size_t i = 0; i < program.axes.size(); ++i) {
      const AxisStop& a = r.stop->axes[i];
      stop_axes[program.axes[i].name] = {{"velocity", a.velocity_at_request},
                                         {"distance", a.distance},
                                         {"v2_over_2a", a.bound_distance},
                                         {"rest_position", a.rest_position},
                                         {"rest_counts", a.rest_counts}};
    }
    stop["axes"] = stop_axes;
    j["stop"] = stop;
  }
  if (result.jitter) {
    const JitterReport& jt = *result.jitter;
    j["jitter_us"] = {{"min", jt.min_ns / 1e3}, {"median", jt.median_ns / 1e3}, {"p99", jt.p99_ns / 1e3},
                      {"max", jt.max_ns / 1e3}, {"overruns", jt.overruns}, {"ticks", jt.ticks}};
  }
  return j;
}

std::string JitterText(const JitterReport& j) {
  char line[192];
  std::snprintf(line, sizeof line,
                "tick jitter: min %.1f us, median %.1f us, p99 %.1f us, max %.1f us; %llu overruns in %llu ticks",
                j.min_ns / 1e3, j.median_ns / 1e3, j.p99_ns / 1e3, j.max_ns / 1e3,
                static_cast<unsigned long long>(j.overruns), static_cast<unsigned long long>(j.ticks));
  return line;
}

std::string SimResultText(const SimProgram& program, const PlantConfig& plants,
                          const SimRunResult& result) {
  std::string text = "sim: " + EscapeControlCharacters(result.report.message) + "\n";
  for (const std::string& line : SimFigureLines(program, plants, result.report)) {
    text += "  " + EscapeControlCharacters(line) + "\n";
  }
  if (result.jitter) text += "  " + JitterText(*result.jitter) + "\n";
  return text;
}

}  // namespace glidepath::host
