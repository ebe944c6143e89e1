// Real time through the binary: `sim --realtime` and `run` (the fakes, its default driver) on a
// two-second scenario at 1 kHz finish and report their tick jitter, whose figures are checked
// for form only (the machine is shared, so the lateness limit is off: --max-late-ms 0); what they
// stream is bit for bit the virtual-time run's.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace glidepath::cli_testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// 2001 ticks: a 1.5 s eased move of two axes, then a 0.5 s dwell with a trigger pulse.
constexpr const char* kTwoSeconds = R"({
  "tick_hz": 1000,
  "axes": [{"name": "slide", "unit": "mm", "counts_per_unit": 80, "v_max": 250, "a_max": 1500},
           {"name": "pan", "unit": "deg", "counts_per_unit": 100, "v_max": 90, "a_max": 360}],
  "moves": [{"path": {"type": "bezier", "points": [[0, 0], [40, 0], [80, 10], [120, 10]]},
             "profile": {"type": "ease", "k1": 0.3, "k2": 0.7, "duration_s": 1.5},
             "dwell_s": 0.5, "trigger_pulse_s": 0.05}],
  "sim": {"stepper_axes": ["slide"]}
})";

// "tick jitter: min M us, median M us, p99 P us, max X us; O overruns in N ticks", each figure a
// number, in order, with N the ticks run. (sscanf, not std::regex: GCC 12's <regex> trips
// -Wmaybe-uninitialized under the sanitizers.)
void ExpectJitterLine(const std::string& out, uint64_t ticks) {
  const size_t at = out.find("tick jitter: ");
  ASSERT_NE(at, std::string::npos) << out;
  double min = 0, median = 0, p99 = 0, max = 0;
  unsigned long long overruns = 0, ran = 0;
  const int fields = std::sscanf(out.c_str() + at,
                                 "tick jitter: min %lf us, median %lf us, p99 %lf us, max %lf us; %llu overruns in %llu ticks",
                                 &min, &median, &p99, &max, &overruns, &ran);
  ASSERT_EQ(fields, 6) << out.substr(at);
  EXPECT_LE(min, median);
  EXPECT_LE(median, p99);
  EXPECT_LE(p99, max);
  EXPECT_LE(overruns, ticks);
  EXPECT_EQ(ran, ticks);
}

TEST(Realtime, SimRealtimeReportsJitterAndStreamsWhatVirtualTimeDoes) {
  const fs::path work = TestWorkDir("realtime_cli_test_work");
  const fs::path scenario = WriteText(work / "two_seconds.json", kTwoSeconds);
  const fs::path virtual_dir = work / "virtual", realtime_dir = work / "realtime";
  fs::remove_all(virtual_dir);
  fs::remove_all(realtime_dir);
  const CliRun virtual_run = RunGlidepath("sim " + scenario.string() + " -o " + virtual_dir.string(), work);
  ASSERT_EQ(virtual_run.status, 0) << virtual_run.err;
  EXPECT_EQ(virtual_run.out.find("tick jitter"), std::string::npos) << "virtual time has no jitter to report";
  const CliRun realtime = RunGlidepath("sim " + scenario.string() + " -o " + realtime_dir.string() + " --realtime --max-late-ms 0", work);
  ASSERT_EQ(realtime.status, 0) << realtime.err;
  ExpectJitterLine(realtime.out, 2001);

  const json summary = json::parse(Slurp(realtime_dir / "summary.json"));
  const json& jitter = summary["sim"]["jitter_us"];
  for (const char* figure : {"min", "median", "p99", "max"}) EXPECT_TRUE(jitter[figure].is_number()) << figure;
  EXPECT_LE(jitter["min"].get<double>(), jitter["median"].get<double>());
  EXPECT_LE(jitter["median"].get<double>(), jitter["p99"].get<double>());
  EXPECT_LE(jitter["p99"].get<double>(), jitter["max"].get<double>());
  EXPECT_TRUE(jitter["overruns"].is_number_unsigned());
  EXPECT_EQ(jitter["ticks"], 2001);

  // Whatever the jitter, the same bits: the plan, what the fakes were sent, and what they did.
  const json virtual_summary = json::parse(Slurp(virtual_dir / "summary.json"));
  EXPECT_EQ(summary["stream_fnv1a64"], virtual_summary["stream_fnv1a64"]);
  EXPECT_EQ(summary["sim"]["streamed_fnv1a64"], virtual_summary["sim"]["streamed_fnv1a64"]);
  EXPECT_EQ(summary["sim"]["streamed_fnv1a64"], summary["stream_fnv1a64"]);
  EXPECT_FALSE(virtual_summary["sim"].contains("jitter_us"));
  for (const char* file : {"setpoints.csv", "trace.csv", "plan.bin"}) {
    EXPECT_TRUE(Slurp(realtime_dir / file) == Slurp(virtual_dir / file)) << file << " differs with --realtime";
  }
}

TEST(Realtime, RunOnTheFakesIsRealTimeAndStreamsThePlan) {
  const fs::path work = TestWorkDir("realtime_cli_test_work");
  const fs::path scenario = WriteText(work / "two_seconds.json", kTwoSeconds);
  const fs::path sim_dir = work / "sim";
  fs::remove_all(sim_dir);
  ASSERT_EQ(RunGlidepath("sim " + scenario.string() + " -o " + sim_dir.string(), work).status, 0);
  const std::string hash = json::parse(Slurp(sim_dir / "summary.json"))["stream_fnv1a64"];

  const CliRun run = RunGlidepath("run " + scenario.string() + " --max-late-ms 0", work);  // --driver sim, the default
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_EQ(run.err, "");
  EXPECT_NE(run.out.find("2001 ticks at 1000 Hz (2.000 s) on sim"), std::string::npos) << run.out;
  ExpectJitterLine(run.out, 2001);
  EXPECT_NE(run.out.find("stream_fnv1a64 " + hash + " (2001 ticks streamed; the plan's " + hash + ")"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("completed 2001 ticks"), std::string::npos) << run.out;

  const CliRun explicit_sim = RunGlidepath("run " + scenario.string() + " --driver sim --max-late-ms 0", work);
  ASSERT_EQ(explicit_sim.status, 0) << explicit_sim.err;
  EXPECT_NE(explicit_sim.out.find("stream_fnv1a64 " + hash + " "), std::string::npos) << explicit_sim.out;
}

// A scripted e-stop under `run` stops the fakes as under `sim`: the same status and line.
TEST(Realtime, RunStopsOnAScriptedEstopLikeSim) {
  const fs::path work = TestWorkDir("realtime_cli_test_work");
  json scenario = json::parse(kTwoSeconds);
  scenario["faults"] = json::array({{{"at_s", 0.5}, {"type", "estop"}}});
  const fs::path file = WriteText(work / "estop.json", scenario.dump());
  const fs::path sim_dir = work / "sim";
  fs::remove_all(sim_dir);
  const CliRun sim = RunGlidepath("sim " + file.string() + " -o " + sim_dir.string(), work);
  const CliRun run = RunGlidepath("run " + file.string() + " --max-late-ms 0", work);
  EXPECT_EQ(sim.status, 3) << sim.err;
  EXPECT_EQ(run.status, 3) << run.err;
  EXPECT_EQ(run.err.rfind("glidepath: stopped: e-stop at 0.500 s: every axis at rest at ", 0), 0u) << run.err;
  EXPECT_EQ(run.err, sim.err);
  const std::string streamed = json::parse(Slurp(sim_dir / "summary.json"))["sim"]["streamed_fnv1a64"];
  EXPECT_NE(run.out.find("stream_fnv1a64 " + streamed + " "), std::string::npos) << run.out;
}

}  // namespace
}  // namespace glidepath::cli_testing
