// What every `glidepath sim` run must satisfy, read back from its files: used by the example and
// fault tests of the binary.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "csv_table.h"

namespace glidepath::cli_testing {

// A sim run's files, read.
struct SimFiles {
  nlohmann::json summary;
  CsvTable setpoints;
  CsvTable trace;
  std::string plot;
};
SimFiles ReadSimFiles(const std::filesystem::path& dir);

// The scenario's examples (host_sim/examples/*.json), sorted: a new example is tested as it lands.
std::vector<std::filesystem::path> ExampleScenarios();

// trace.csv's column of the setpoint of `axis` (an index), and that setpoint on `row`.
std::size_t TraceSetpointColumn(const SimFiles& files, std::size_t axis);
long long TraceSetpoint(const SimFiles& files, std::size_t row, std::size_t axis);

// The [first, last] ticks on which trace.csv has the camera trigger on.
std::vector<std::pair<long long, long long>> TriggerPulses(const SimFiles& files);

// Checks the files against each other and against the scenario, whatever the run's outcome:
// - setpoints.csv: `tick,time_s,` and the axis names, one row per program tick;
// - trace.csv: `tick,time_s`, NAME_setpoint/_actual/_error per axis, trigger, state; one row per
//   simulated tick, error = setpoint - actual;
// - plot.svg: a whole SVG document naming every axis;
// - summary.json's sim figures: the largest following error is the trace's, and within what
//   the servo's settings predict (PredictedMaxFollowingError at the program's peak acceleration,
//   or a_max during a controlled stop) while no drive limit acted; a stepper's step count is
//   the setpoint stream's, no step lost or added;
// - the ticks that ran on the program match setpoints.csv (up to `compare_ticks` of them).
void ExpectConsistentSimFiles(const nlohmann::json& scenario, const SimFiles& files, std::size_t compare_ticks);

}  // namespace glidepath::cli_testing
