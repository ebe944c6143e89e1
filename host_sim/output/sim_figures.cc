// The run's figures, one line each: drives, trigger pulses and underruns, the stop.
#include "glidepath/host/output/sim_figures.h"

#include <cstdio>

namespace glidepath::host {

std::string AxisUnitName(const SimAxis& axis) { return axis.unit.empty() ? "units" : axis.unit; }

std::vector<std::string> SimFigureLines(const SimProgram& program, const PlantConfig& plants, const SimReport& report) {
  std::vector<std::string> lines;
  char line[256];
  for (size_t i = 0; i < program.axes.size(); ++i) {
    const SimAxis& a = program.axes[i];
    const AxisRunSummary& s = report.axes[i];
    if (plants.axes[i].stepper) {
      std::snprintf(line, sizeof line, "%s (stepper): %llu steps forward, %llu back, peak %.0f steps/s",
                    a.name.c_str(), static_cast<unsigned long long>(s.forward_steps),
                    static_cast<unsigned long long>(s.backward_steps), s.peak_step_hz);
    } else {
      const ServoSettings& servo = plants.axes[i].servo;
      std::snprintf(line, sizeof line,
                    "%s (servo %.3g Hz, \u03b6 %.3g): max following error %.2f counts (%.4g %s)%s",
                    a.name.c_str(), servo.natural_hz, servo.damping, s.max_following_error,
                    s.max_following_error / a.counts_per_unit, AxisUnitName(a).c_str(),
                    s.saturated_ticks > 0 ? ", drive limits reached" : "");
    }
    lines.push_back(line);
    if (plants.axes[i].resonance) {
      const ResonanceSettings& mode = *plants.axes[i].resonance;
      const std::optional<double> residual = ResidualVibration(program, report, i);
      char amount[96] = "none watched (no settled tick)";
      if (residual)
        std::snprintf(amount, sizeof amount, "%.4g %s", *residual, AxisUnitName(a).c_str());
      std::snprintf(line, sizeof line, "%s load (%.3g Hz, \u03b6 %.3g): residual vibration %s",
                    a.name.c_str(), mode.freq_hz, mode.damping, amount);
      lines.push_back(line);
    }
  }
  std::snprintf(line, sizeof line, "trigger pulses: %llu   underrun ticks: %llu",
                static_cast<unsigned long long>(report.trigger_pulses),
                static_cast<unsigned long long>(report.underrun_ticks));
  lines.push_back(line);
  if (report.stop) {
    const StopReport& stop = *report.stop;
    std::snprintf(line, sizeof line, "stop (%s): requested at %.3f s, at rest at %.3f s", stop.cause.c_str(),
                  static_cast<double>(stop.request_tick) / program.tick_hz,
                  static_cast<double>(stop.rest_tick) / program.tick_hz);
    lines.push_back(line);
    for (size_t i = 0; i < program.axes.size(); ++i) {
      const SimAxis& a = program.axes[i];
      const AxisStop& s = stop.axes[i];
      std::snprintf(line, sizeof line, "  %s: from %.4g %s/s in %.4g %s (v\u00b2/2a = %.4g), rest at %.6g",
                    a.name.c_str(), s.velocity_at_request, AxisUnitName(a).c_str(), s.distance,
                    AxisUnitName(a).c_str(), s.bound_distance, s.rest_position);
      lines.push_back(line);
    }
  }
  return lines;
}

}  // namespace glidepath::host
