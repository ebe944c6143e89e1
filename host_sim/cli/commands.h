// The subcommands of `glidepath`, each a function from its parsed arguments to an exit status.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace glidepath::host::cli {

struct PlanArgs {
  std::string scenario;
  std::string machine;  // --machine, for a G-code program
  std::string out_dir;
  std::optional<uint32_t> tick_hz;
  bool realtime = false;  // sim: pace the ticks on the host clock and report the jitter
};

// Each throws InputError for bad input (main prints it and exits 2); returns 0 on success.
int RunPlan(const PlanArgs& args);      // plan.bin, plan.h, report.json
int RunSim(const PlanArgs& args);       // setpoints.csv, summary.json, trace.csv, plot.svg (+ plan.bin)
int RunStream(const std::string& plan_file, const std::string& out_dir);  // a plan blob's stream
int RunLength(const std::string& scenario);
int RunCompare(const std::string& scenario, bool json);
int RunDemo(const std::string& out_dir);

}  // namespace glidepath::host::cli
