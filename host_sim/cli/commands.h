// The subcommands of `glidepath`, each a function from its parsed arguments to an exit status.
#pragma once

#include <cstdint>
#include <optional>
#include <initializer_list>
#include <string>
#include <vector>

namespace glidepath::host::cli {

struct PlanArgs {
  std::string scenario;
  std::string machine;  // --machine, for a G-code program
  std::string out_dir;
  std::optional<uint32_t> tick_hz;
  bool realtime = false;  // sim: pace the ticks on the host clock and report the jitter
  std::string outputs;    // sim: --outputs, the files to write ("" = all of them)
  uint32_t trace_every = 1;  // sim: --trace-every, trace.csv's decimation
  uint32_t max_late_ms = 20;  // sim --realtime: a tick later than this stops the run; 0: off
};

// The files a command writes, chosen by --outputs: comma-separated names from `known` (the
// file names without their extension); an empty list means all of them. Throws InputError
// ("--outputs", "", ...) for an unknown or repeated name or an empty item.
class OutputChoice {
 public:
  OutputChoice(const std::string& list, std::initializer_list<const char*> known);
  bool Wants(const std::string& name) const;

 private:
  std::vector<std::string> chosen_;
};

// Each throws InputError for bad input (main prints it and exits 2); returns 0 on success.
int RunPlan(const PlanArgs& args);      // plan.bin, plan.h, report.json
int RunSim(const PlanArgs& args);       // setpoints.csv, summary.json, trace.csv, plot.svg (+ plan.bin)
int RunStream(const std::string& plan_file, const std::string& out_dir, const std::string& outputs);  // a plan blob's stream
// A plan blob (validated) cut into checked chunks for a firmware's link: DIR/plan.chunks.
int RunChunk(const std::string& plan_file, const std::string& out_dir, uint32_t chunk_bytes);
int RunLength(const std::string& scenario);
int RunCompare(const std::string& scenario, bool json);
int RunDemo(const std::string& out_dir);

}  // namespace glidepath::host::cli
