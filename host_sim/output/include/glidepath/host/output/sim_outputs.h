// SimOutputs: one simulation run with its files (trace.csv, plot.svg) and its summary.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/host/fakes/realtime_clock.h"
#include "glidepath/host/output/output_dir.h"
#include "glidepath/host/sim/faults.h"
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/simulation.h"

namespace glidepath::host {

struct SimRunSettings {
  std::string title;      // plot.svg's heading
  bool realtime = false;  // pace the ticks on the host clock (RealtimeClock) and report jitter
  bool progress = true;   // the progress line on stderr (shown only on a terminal, after 1 s)
  bool trace = true;      // write trace.csv
  uint32_t trace_every = 1;  // trace.csv's decimation (TraceCsvWriter's `every`)
  bool plot = true;       // write plot.svg
  const SignalCounter* signals = nullptr;  // answered by the loop (SimRunOptions::signals)
  int64_t max_late_ns = 0;                 // realtime: a tick later than this stops the run (0: off)
};

struct SimRunResult {
  SimReport report;
  std::optional<JitterReport> jitter;  // with realtime
};

// Builds the fake machine, runs `source` through it (FakeClock or RealtimeClock), and adds
// trace.csv and plot.svg (those the settings ask for) to `out` (the caller commits `out` with
// its own files).
SimRunResult RunSimulationToDir(const SimProgram& program, const PlantConfig& plants,
                                const std::vector<Fault>& faults, TickSource& source,
                                const SimRunSettings& settings, OutputDir& out);

// The run as JSON, for summary.json's "sim" member: outcome, message, ticks, underrun ticks,
// trigger pulses, per axis the largest following error (counts and units), drive-limit ticks,
// steps; the stop, and the jitter when real-time.
nlohmann::json SimResultJson(const SimProgram& program, const PlantConfig& plants,
                             const SimRunResult& result);

// The tick jitter in one line, as `sim --realtime` and `run` print it:
// "tick jitter: min M us, median M us, p99 P us, max X us; O overruns in N ticks".
std::string JitterText(const JitterReport& jitter);

// The same in a few lines of text for the terminal.
std::string SimResultText(const SimProgram& program, const PlantConfig& plants,
                          const SimRunResult& result);

}  // namespace glidepath::host
