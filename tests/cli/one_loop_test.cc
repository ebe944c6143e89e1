// One loop for every command: the same faults through `sim`, `sim --realtime` and `run --driver
// sim` end the same way (status, stop line, streamed hash); and the signals, through the binary.
// The machine is shared, so the real-time runs turn the lateness limit off (--max-late-ms 0)
// except where it is the subject.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace glidepath::cli_testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// 2001 ticks at 1 kHz: a 1.5 s eased move of two servo axes, then a 0.5 s dwell.
json TwoSeconds() {
  return json::parse(R"({
    "tick_hz": 1000,
    "axes": [{"name": "slide", "unit": "mm", "counts_per_unit": 80, "v_max": 250, "a_max": 1500},
             {"name": "pan", "unit": "deg", "counts_per_unit": 100, "v_max": 90, "a_max": 360}],
    "moves": [{"path": {"type": "bezier", "points": [[0, 0], [40, 0], [80, 10], [120, 10]]},
               "profile": {"type": "ease", "k1": 0.3, "k2": 0.7, "duration_s": 1.5},
               "dwell_s": 0.5, "trigger_pulse_s": 0.05}]
  })");
}

// "stream_fnv1a64 HASH (N ticks streamed; ...": HASH from run's stdout.
std::string RunStreamed(const std::string& out) {
  const std::string key = "stream_fnv1a64 ";
  const size_t at = out.find(key);
  return at == std::string::npos ? "" : out.substr(at + key.size(), 16);
}

struct Ending {
  int status = -1;
  std::string err;       // the stop line (stderr)
  std::string streamed;  // FNV-1a of what the devices accepted
};

struct FaultCase {
  const char* name;
  json fault;
  int status;
  const char* line_start;
};

class OneLoop : public ::testing::TestWithParam<FaultCase> {};

TEST_P(OneLoop, SimRealtimeAndRunEndAlike) {
  const FaultCase& c = GetParam();
  const fs::path work = TestWorkDir("one_loop_test_work");
  json scenario = TwoSeconds();
  scenario["faults"] = json::array({c.fault});
  const fs::path file = WriteText(work / "scenario.json", scenario.dump());
  std::vector<Ending> endings;
  for (const char* flags : {"", " --realtime --max-late-ms 0"}) {
    const fs::path dir = work / (flags[0] == '\0' ? "virtual" : "realtime");
    fs::remove_all(dir);
    const CliRun sim = RunGlidepath("sim " + file.string() + " -o " + dir.string() + flags, work);
    const json summary = json::parse(Slurp(dir / "summary.json"));
    endings.push_back({sim.status, sim.err, summary["sim"]["streamed_fnv1a64"]});
  }
  const CliRun run = RunGlidepath("run " + file.string() + " --driver sim --max-late-ms 0", work);
  endings.push_back({run.status, run.err, RunStreamed(run.out)});

  EXPECT_EQ(endings[0].status, c.status) << endings[0].err;
  EXPECT_EQ(endings[0].err.rfind(c.line_start, 0), 0u) << endings[0].err;
  for (size_t i = 1; i < endings.size(); ++i) {
    EXPECT_EQ(endings[i].status, endings[0].status) << "path " << i << ": " << endings[i].err;
    EXPECT_EQ(endings[i].err, endings[0].err) << "path " << i;
    EXPECT_EQ(endings[i].streamed, endings[0].streamed) << "path " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, OneLoop,
    ::testing::Values(
        FaultCase{"estop", {{"at_s", 0.5}, {"type", "estop"}}, 3, "glidepath: stopped: e-stop at 0.500 s: every axis at rest at "},
        FaultCase{"limit_toward", {{"at_s", 0.5}, {"type", "limit"}, {"axis", "slide"}, {"end", "max"}}, 3,
                  "glidepath: stopped: max limit switch on axis \"slide\" at 0.500 s: every axis at rest at "},
        // Moving away from the min switch goes on; standing on it at the move's end stops.
        FaultCase{"limit_away", {{"at_s", 0.5}, {"type", "limit"}, {"axis", "slide"}, {"end", "min"}}, 3,
                  "glidepath: stopped: min limit switch on axis \"slide\" at 1.50"},
        FaultCase{"drive_timeout", {{"at_s", 0.5}, {"type", "drive_timeout"}, {"axis", "pan"}}, 4,
                  "glidepath: failed: axis \"pan\": drive stopped answering (timeout) at 0.500 s; the other axes came "
                  "to a controlled stop at "},
        FaultCase{"drive_error", {{"at_s", 0.5}, {"type", "drive_error"}, {"axis", "slide"}, {"message", "E.21"}}, 4,
                  "glidepath: failed: axis \"slide\": drive reports a fault: E.21 at 0.500 s; the other axes came to a "
                  "controlled stop at "},
        FaultCase{"starve", {{"at_s", 0.5}, {"type", "starve"}, {"duration_s", 0.2}}, 0, ""}),
    [](const ::testing::TestParamInfo<FaultCase>& info) { return std::string(info.param.name); });

// A slow one-axis move, so that a stop takes a while: 0 -> 100 mm in about 2.3 s, then a stop
// from 60 mm/s at 100 mm/s^2 takes 0.6 s.
fs::path SlowScenario(const fs::path& work) {
  return WriteText(work / "slow.json", R"({
    "tick_hz": 1000,
    "axes": [{"name": "x", "unit": "mm", "counts_per_unit": 80, "v_max": 60, "a_max": 100}],
    "moves": [{"path": {"type": "polyline", "points": [[0], [100]]},
               "profile": {"type": "trapezoid", "v_max": 60, "a_max": 100}}]
  })");
}

// Signals and lateness are about the process on the machine's own clock: under user-mode
// emulation (the aarch64 build under qemu-aarch64) the signalled run printed nothing within 60 s.
// They run natively, in the release and asan builds.
#if defined(GLIDEPATH_TESTS_UNDER_EMULATION)
#define GLIDEPATH_NATIVE_ONLY() GTEST_SKIP() << "signals and lateness run natively, not under qemu-user"
#else
#define GLIDEPATH_NATIVE_ONLY() static_cast<void>(0)
#endif

void ExpectSignalStop(int signal, const std::string& name) {
  const fs::path work = TestWorkDir("one_loop_test_work");
  BackgroundGlidepath run("run " + SlowScenario(work).string() + " --driver sim --max-late-ms 0", work);
  ASSERT_TRUE(run.WaitForOutput("glidepath run: ", 60000));
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));  // at speed
  run.Signal(signal);
  const CliRun ended = run.Wait();
  EXPECT_EQ(ended.status, 3) << ended.out << ended.err;
  EXPECT_EQ(ended.err.rfind("glidepath: stopped: " + name + " at ", 0), 0u) << ended.err;
  EXPECT_NE(ended.err.find(": every axis at rest at "), std::string::npos) << ended.err;
  EXPECT_NE(ended.out.find("tick jitter: "), std::string::npos) << ended.out;
}

TEST(Signals, SigintDuringRunStopsUnderControlAndExitsThree) { GLIDEPATH_NATIVE_ONLY(); ExpectSignalStop(SIGINT, "SIGINT"); }
TEST(Signals, SigtermDuringRunStopsUnderControlAndExitsThree) { GLIDEPATH_NATIVE_ONLY(); ExpectSignalStop(SIGTERM, "SIGTERM"); }
TEST(Signals, SighupDuringRunStopsUnderControlAndExitsThree) { GLIDEPATH_NATIVE_ONLY(); ExpectSignalStop(SIGHUP, "SIGHUP"); }

TEST(Signals, ASecondSignalWhileStoppingHoldsAtOnce) {
  GLIDEPATH_NATIVE_ONLY();
  const fs::path work = TestWorkDir("one_loop_test_work");
  BackgroundGlidepath run("run " + SlowScenario(work).string() + " --max-late-ms 0", work);
  ASSERT_TRUE(run.WaitForOutput("glidepath run: ", 60000));
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  run.Signal(SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the stop takes 0.6 s
  run.Signal(SIGTERM);
  const CliRun ended = run.Wait();
  EXPECT_EQ(ended.status, 3) << ended.out << ended.err;
  EXPECT_EQ(ended.err.rfind("glidepath: stopped: SIGINT at ", 0), 0u) << ended.err;
  EXPECT_NE(ended.err.find(", then SIGTERM at "), std::string::npos) << ended.err;
  EXPECT_NE(ended.err.find(" while stopping: held at once"), std::string::npos) << ended.err;
}

TEST(Signals, SimRealtimeStopsUnderControlAndWritesItsFiles) {
  GLIDEPATH_NATIVE_ONLY();
  const fs::path work = TestWorkDir("one_loop_test_work");
  const fs::path dir = work / "out";
  fs::remove_all(dir);
  BackgroundGlidepath sim("sim " + SlowScenario(work).string() + " --realtime --max-late-ms 0 -o " + dir.string(), work);
  // The trace's temporary appears when the loop is about to start.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool started = false;
  while (!started && std::chrono::steady_clock::now() < deadline) {
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(dir, error)) {
      started = started || entry.path().filename().string().find("trace") != std::string::npos;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(started);
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  sim.Signal(SIGTERM);
  const CliRun ended = sim.Wait();
  EXPECT_EQ(ended.status, 3) << ended.err;
  EXPECT_EQ(ended.err.rfind("glidepath: stopped: SIGTERM at ", 0), 0u) << ended.err;
  const json summary = json::parse(Slurp(dir / "summary.json"));
  EXPECT_EQ(summary["sim"]["outcome"], "stopped");
  EXPECT_EQ(summary["sim"]["stop"]["cause"], "SIGTERM");
}

// A run frozen for 150 ms (SIGSTOP, SIGCONT) mid-move wakes up with one tick far too late.
CliRun FrozenRun(const std::string& flags) {
  const fs::path work = TestWorkDir("one_loop_test_work");
  BackgroundGlidepath run("run " + SlowScenario(work).string() + flags, work);
  EXPECT_TRUE(run.WaitForOutput("glidepath run: ", 60000));
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  run.Signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  run.Signal(SIGCONT);
  return run.Wait();
}

TEST(Lateness, ATickLaterThanMaxLateMsStopsUnderControlAndExitsFive) {
  GLIDEPATH_NATIVE_ONLY();
  const CliRun run = FrozenRun("");
  EXPECT_EQ(run.status, 5) << run.out << run.err;
  EXPECT_EQ(run.err.rfind("glidepath: failed: the runtime fell behind: tick ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find(" ms late (the limit is 20.000 ms, --max-late-ms); every axis at rest at "), std::string::npos)
      << run.err;
}

TEST(Lateness, MaxLateMsZeroCountsTheOverrunsAndCompletes) {
  GLIDEPATH_NATIVE_ONLY();
  const CliRun run = FrozenRun(" --max-late-ms 0");
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  unsigned long long overruns = 0;
  const size_t at = run.out.find("us; ");
  ASSERT_NE(at, std::string::npos) << run.out;
  ASSERT_EQ(std::sscanf(run.out.c_str() + at, "us; %llu overruns", &overruns), 1) << run.out;
  EXPECT_GT(overruns, 0u) << run.out;
}

// Virtual time: nothing moves, so a signal ends the run at once, with no file left behind.
void ExpectPlainSimInterrupted(int signal, int status) {
  const fs::path work = TestWorkDir("one_loop_test_work");
  const fs::path dir = work / "out";
  fs::remove_all(dir);
  json scenario = json::parse(Slurp(SlowScenario(work)));
  scenario["tick_hz"] = 100000;  // 230,000 ticks: long enough to be signalled mid-run
  const fs::path file = WriteText(work / "long.json", scenario.dump());
  BackgroundGlidepath sim("sim " + file.string() + " -o " + dir.string(), work);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool started = false;
  while (!started && std::chrono::steady_clock::now() < deadline) {
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(dir, error)) {
      started = started || entry.path().filename().string().find("trace") != std::string::npos;
    }
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(started);
  sim.Signal(signal);
  const CliRun ended = sim.Wait();
  EXPECT_EQ(ended.status, status) << ended.err;
  EXPECT_NE(ended.err.find("glidepath: interrupted: "), std::string::npos) << ended.err;
  std::error_code error;
  EXPECT_TRUE(!fs::exists(dir) || fs::is_empty(dir)) << "files left in " << dir;
}

// glidepath plan writes its files as it plans (plan.bin's temporary from the first move): a
// signal ends it between moves, and neither the temporaries nor the directory it made remain.
void ExpectPlanInterrupted(int signal, int status) {
  const fs::path work = TestWorkDir("one_loop_test_work");
  const fs::path dir = work / "plan_out";
  fs::remove_all(dir);
  json axes = json::array();
  for (const char* name : {"X", "Y"}) {
    axes.push_back({{"name", name}, {"unit", "mm"}, {"counts_per_unit", 1000}, {"v_max", 200}, {"a_max", 2000}});
  }
  const fs::path machine = WriteText(work / "plan_machine.json", json{{"tick_hz", 1000}, {"axes", axes}}.dump());
  std::string program = "G21 G90 G61\n";
  for (int k = 1; k <= 100000; ++k) {  // seconds to plan: long enough to be signalled mid-way
    program += "G1 X" + std::to_string(k % 2 == 0 ? 0 : 1) + " Y" + std::to_string(k) + " F6000\n";
  }
  const fs::path file = WriteText(work / "long.ngc", program + "M2\n");
  BackgroundGlidepath plan("plan " + file.string() + " --machine " + machine.string() + " -o " + dir.string(), work);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool started = false;
  while (!started && std::chrono::steady_clock::now() < deadline) {
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(dir, error)) {
      started = started || entry.path().filename().string().find("plan.bin.partial") != std::string::npos;
    }
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(started);
  plan.Signal(signal);
  const CliRun ended = plan.Wait();
  EXPECT_EQ(ended.status, status) << ended.err;
  EXPECT_EQ(ended.err.rfind("glidepath: interrupted: ", 0), 0u) << ended.err;
  EXPECT_FALSE(fs::exists(dir)) << "the run made " << dir << " and should have taken it away";
}

TEST(Signals, PlanRemovesItsTemporariesAndExits130OnSigint) { GLIDEPATH_NATIVE_ONLY(); ExpectPlanInterrupted(SIGINT, 130); }
TEST(Signals, PlanRemovesItsTemporariesAndExits143OnSigterm) { GLIDEPATH_NATIVE_ONLY(); ExpectPlanInterrupted(SIGTERM, 143); }

TEST(Signals, PlainSimRemovesItsTemporariesAndExits130OnSigint) { GLIDEPATH_NATIVE_ONLY(); ExpectPlainSimInterrupted(SIGINT, 130); }
TEST(Signals, PlainSimRemovesItsTemporariesAndExits143OnSigterm) { GLIDEPATH_NATIVE_ONLY(); ExpectPlainSimInterrupted(SIGTERM, 143); }

}  // namespace
}  // namespace glidepath::cli_testing
