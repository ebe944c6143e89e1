// The checks of a sim run's files: layouts, cross-file agreement, following error, step counts.
#include "sim_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "cli_runner.h"
#include "glidepath/host/fakes/servo_plant.h"

namespace glidepath::cli_testing {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The servo settings that matter to the prediction (natural frequency, damping), as
// host_sim/README.md's "sim" object sets them: defaults, then "servo", then "axes".NAME.
host::ServoSettings ServoOf(const json& scenario, const std::string& axis) {
  host::ServoSettings settings;
  if (!scenario.contains("sim")) return settings;
  const json& sim = scenario["sim"];
  for (const json* level : {sim.contains("servo") ? &sim["servo"] : nullptr,
                            sim.contains("axes") && sim["axes"].contains(axis) ? &sim["axes"][axis] : nullptr}) {
    if (level == nullptr) continue;
    settings.natural_hz = level->value("natural_hz", settings.natural_hz);
    settings.damping = level->value("damping", settings.damping);
  }
  return settings;
}

bool IsStepper(const json& scenario, const std::string& axis) {
  if (!scenario.contains("sim") || !scenario["sim"].contains("stepper_axes")) return false;
  const json& steppers = scenario["sim"]["stepper_axes"];
  return std::find(steppers.begin(), steppers.end(), axis) != steppers.end();
}

bool HasResonance(const json& scenario, const std::string& axis) {
  const json* sim = scenario.contains("sim") ? &scenario["sim"] : nullptr;
  return sim && sim->contains("axes") && (*sim)["axes"].contains(axis) &&
         (*sim)["axes"][axis].contains("resonance");
}

void ExpectLayouts(const json& scenario, const SimFiles& files) {
  std::vector<std::string> setpoints_header = {"tick", "time_s"}, trace_header = {"tick", "time_s"};
  for (const json& axis : scenario["axes"]) {
    const std::string name = axis["name"];
    setpoints_header.push_back(name);
    for (const char* column : {"_setpoint", "_actual", "_error"}) trace_header.push_back(name + column);
    if (HasResonance(scenario, name)) trace_header.push_back(name + "_load");
  }
  trace_header.push_back("trigger");
  trace_header.push_back("state");
  EXPECT_EQ(files.setpoints.header, setpoints_header);
  EXPECT_EQ(files.trace.header, trace_header);
  EXPECT_EQ(files.setpoints.rows.size(), files.summary["ticks"].get<std::size_t>());
  EXPECT_EQ(files.trace.rows.size(), files.summary["sim"]["ticks"].get<std::size_t>());
  for (std::size_t row = 0; row < files.trace.rows.size(); ++row) {
    ASSERT_EQ(files.trace.Integer(row, 0), static_cast<long long>(row));
  }
  EXPECT_EQ(files.plot.rfind("<svg", 0) == 0 || files.plot.rfind("<?xml", 0) == 0, true) << files.plot.substr(0, 80);
  const std::size_t end = files.plot.find_last_not_of(" \n");
  EXPECT_TRUE(end != std::string::npos && files.plot.compare(end - 5, 6, "</svg>") == 0);
  for (const json& axis : scenario["axes"]) {
    EXPECT_NE(files.plot.find(axis["name"].get<std::string>()), std::string::npos) << "plot.svg lacks " << axis["name"];
  }
  const std::string streamed = files.summary["sim"]["streamed_fnv1a64"];
  EXPECT_EQ(streamed.size(), 16u);
}

// The trace's largest following error is the summary's (or, when the run ended in a fault, that
// of the ticks before it is no more: a dead drive's motor stays where it died, off the stream).
void ExpectServoAxis(const json& scenario, const SimFiles& files, std::size_t a, std::size_t compare_ticks) {
  const json& axis = scenario["axes"][a];
  const std::string name = axis["name"];
  const json& figures = files.summary["sim"]["axes"][name];
  EXPECT_EQ(figures["kind"], "servo") << name;
  double largest = 0;
  const std::size_t error_column = TraceSetpointColumn(files, a) + 2;
  for (std::size_t row = 0; row < files.trace.rows.size(); ++row) {
    const double setpoint = files.trace.Number(row, error_column - 2), actual = files.trace.Number(row, error_column - 1);
    const double error = files.trace.Number(row, error_column);
    ASSERT_NEAR(error, setpoint - actual, 0.0011) << name << " tick " << row;
    if (row < compare_ticks) largest = std::max(largest, std::fabs(error));
  }
  const double reported = figures["max_following_error_counts"];
  if (compare_ticks >= files.trace.rows.size()) {
    EXPECT_NEAR(largest, reported, 0.0011) << name;
  } else {
    EXPECT_LE(largest, reported + 0.0011) << name;
  }
  if (figures["drive_limit_ticks"].get<uint64_t>() > 0) return;  // the prediction assumes no limit acted
  const double counts_per_unit = axis["counts_per_unit"];
  double peak = files.summary["axes"][a]["max_acceleration"].get<double>() * counts_per_unit;
  if (files.summary["sim"].contains("stop") && axis.contains("a_max")) {
    peak = std::max(peak, axis["a_max"].get<double>() * counts_per_unit);
  }
  const uint32_t tick_hz = files.summary["tick_hz"];
  if (files.summary["sim"]["underrun_ticks"].get<uint64_t>() > 0) {
    // An underrun holds at once and the resume starts at speed: velocity steps the plan does not
    // have, an acceleration of up to the largest step per tick over one tick.
    long long step = 0;
    for (std::size_t row = 1; row < files.trace.rows.size(); ++row) {
      step = std::max(step, std::llabs(TraceSetpoint(files, row, a) - TraceSetpoint(files, row - 1, a)));
    }
    peak = std::max(peak, static_cast<double>(step) * tick_hz * tick_hz);
  }
  const double predicted = host::PredictedMaxFollowingError(ServoOf(scenario, name), tick_hz, peak);
  EXPECT_LE(reported, predicted) << name << ": following error beyond the plant's prediction";
}

void ExpectStepperAxis(const json& scenario, const SimFiles& files, std::size_t a) {
  const std::string name = scenario["axes"][a]["name"];
  const json& figures = files.summary["sim"]["axes"][name];
  EXPECT_EQ(figures["kind"], "stepper") << name;
  long long forward = 0, backward = 0;
  for (std::size_t row = 1; row < files.trace.rows.size(); ++row) {
    const long long change = TraceSetpoint(files, row, a) - TraceSetpoint(files, row - 1, a);
    (change > 0 ? forward : backward) += std::llabs(change);
  }
  EXPECT_EQ(figures["forward_steps"].get<long long>(), forward) << name;
  EXPECT_EQ(figures["backward_steps"].get<long long>(), backward) << name;
}

}  // namespace

SimFiles ReadSimFiles(const fs::path& dir) {
  SimFiles files;
  files.summary = json::parse(Slurp(dir / "summary.json"));
  files.setpoints = ReadCsv(dir / "setpoints.csv");
  files.trace = ReadCsv(dir / "trace.csv");
  files.plot = Slurp(dir / "plot.svg");
  return files;
}

std::vector<fs::path> ExampleScenarios() {
  std::vector<fs::path> examples;
  for (const fs::directory_entry& entry : fs::directory_iterator(fs::path(GLIDEPATH_SOURCE_DIR) / "host_sim/examples")) {
    if (entry.path().extension() == ".json") examples.push_back(entry.path());
  }
  std::sort(examples.begin(), examples.end());
  return examples;
}

std::size_t TraceSetpointColumn(const SimFiles& files, std::size_t axis) {
  // Each axis's columns start with NAME_setpoint (NAME_load follows NAME_error for a resonance).
  const std::string suffix = "_setpoint";
  std::size_t seen = 0;
  for (std::size_t i = 2; i < files.trace.header.size(); ++i) {
    const std::string& cell = files.trace.header[i];
    const bool setpoint = cell.size() > suffix.size() &&
                          cell.compare(cell.size() - suffix.size(), suffix.size(), suffix) == 0;
    if (setpoint && seen++ == axis) return i;
  }
  ADD_FAILURE() << "trace.csv has no setpoint column for axis " << axis;
  return 2;
}

long long TraceSetpoint(const SimFiles& files, std::size_t row, std::size_t axis) {
  return files.trace.Integer(row, TraceSetpointColumn(files, axis));
}

std::vector<std::pair<long long, long long>> TriggerPulses(const SimFiles& files) {
  std::vector<std::pair<long long, long long>> pulses;
  const std::size_t column = files.trace.header.size() - 2;
  bool on = false;
  for (std::size_t row = 0; row < files.trace.rows.size(); ++row) {
    const bool now = files.trace.rows[row][column] == "1";
    if (now && !on) pulses.push_back({static_cast<long long>(row), static_cast<long long>(row)});
    if (now) pulses.back().second = static_cast<long long>(row);
    on = now;
  }
  return pulses;
}

namespace {

// An axis with a resonance: one residual per planned move (null or >= 0), the largest of them,
// and the load's column in trace.csv within reach of the carriage.
void ExpectResonanceAxis(const json& scenario, const SimFiles& files, std::size_t a) {
  const std::string name = scenario["axes"][a]["name"];
  const json& figures = files.summary["sim"]["axes"][name];
  ASSERT_TRUE(figures.contains("residual_vibration_per_move")) << name;
  const json& per_move = figures["residual_vibration_per_move"];
  // One per planned move the run reached: all of them when it completed.
  if (files.summary["sim"]["outcome"] == "completed") {
    EXPECT_EQ(per_move.size(), files.summary["move_list"].size()) << name;
  } else {
    EXPECT_LE(per_move.size(), files.summary["move_list"].size()) << name;
  }
  double largest = -1.0;
  for (const json& peak : per_move) {
    if (peak.is_null()) continue;
    EXPECT_GE(peak.get<double>(), 0.0) << name;
    largest = std::max(largest, peak.get<double>());
  }
  if (largest >= 0.0) {
    EXPECT_EQ(figures["residual_vibration"].get<double>(), largest) << name;
  }
  const std::size_t load = files.trace.Column(name + "_load");
  EXPECT_EQ(load, TraceSetpointColumn(files, a) + 3) << name;
}

}  // namespace

void ExpectConsistentSimFiles(const json& scenario, const SimFiles& files, std::size_t compare_ticks) {
  ExpectLayouts(scenario, files);
  if (::testing::Test::HasFatalFailure()) return;
  const std::size_t axes = scenario["axes"].size();
  for (std::size_t a = 0; a < axes; ++a) {
    const std::string name = scenario["axes"][a]["name"];
    if (IsStepper(scenario, name)) {
      ExpectStepperAxis(scenario, files, a);
    } else {
      ExpectServoAxis(scenario, files, a, compare_ticks);
    }
    if (HasResonance(scenario, name)) ExpectResonanceAxis(scenario, files, a);
  }
  const std::size_t ticks = std::min({compare_ticks, files.trace.rows.size(), files.setpoints.rows.size()});
  for (std::size_t row = 0; row < ticks; ++row) {
    for (std::size_t a = 0; a < axes; ++a) {
      ASSERT_EQ(TraceSetpoint(files, row, a), files.setpoints.Integer(row, 2 + a)) << "tick " << row << " axis " << a;
    }
  }
}

}  // namespace glidepath::cli_testing
