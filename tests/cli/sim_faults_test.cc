// Every kind of scripted fault through `glidepath sim`: the exit status, the one stderr line that
// names the cause and where the axes came to rest, the outputs still consistent, stops within
// the axes' a_max (no shorter than v^2/2a), and never a hang (the runner's and ctest's timeouts).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "sim_checks.h"

namespace glidepath::cli_testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct FaultRun {
  json scenario;
  CliRun run;
  SimFiles files;
};

json CameraSlider() {
  return json::parse(Slurp(fs::path(GLIDEPATH_SOURCE_DIR) / "host_sim/examples/camera_slider.json"));
}

// A circle through 240 Catmull-Rom points in 4 s: more segments than the host's queue holds, so
// that a starved main loop really runs the queue dry.
json ManyPieceCircle() {
  json points = json::array();
  for (int i = 0; i <= 240; ++i) {
    const double angle = 2 * M_PI * i / 240;
    points.push_back({std::round(50 * std::cos(angle) * 1e4) / 1e4, std::round(50 * std::sin(angle) * 1e4) / 1e4});
  }
  json scenario = json::parse(R"({
    "tick_hz": 1000,
    "axes": [{"name": "x", "unit": "mm", "counts_per_unit": 100, "v_max": 200, "a_max": 2000},
             {"name": "y", "unit": "mm", "counts_per_unit": 100, "v_max": 200, "a_max": 2000}],
    "moves": [{"profile": {"type": "ease", "k1": 0.2, "k2": 0.8, "duration_s": 4}}]
  })");
  scenario["moves"][0]["path"] = {{"type", "catmull-rom"}, {"points", points}};
  return scenario;
}

FaultRun SimulateWith(json scenario, const json& fault) {
  const fs::path work = TestWorkDir("sim_cli_test_work");
  const fs::path out = work / "out";
  fs::remove_all(out);
  scenario["faults"] = json::array({fault});
  const fs::path file = WriteText(work / "scenario.json", scenario.dump(2));
  FaultRun result;
  result.scenario = scenario;
  result.run = RunGlidepath("sim " + file.string() + " -o " + out.string(), work);
  EXPECT_NE(result.run.status, kCliTimedOut) << "glidepath sim hung";
  if (fs::exists(out / "summary.json")) result.files = ReadSimFiles(out);
  return result;
}

// "slide 150.000 mm, pan 12.000 deg, tilt -2.000 deg": where the summary says each axis rests.
std::string RestPositions(const FaultRun& fault) {
  std::string text;
  for (const json& axis : fault.scenario["axes"]) {
    const std::string name = axis["name"];
    char item[96];
    std::snprintf(item, sizeof item, "%s%s %.3f %s", text.empty() ? "" : ", ", name.c_str(),
                  fault.files.summary["sim"]["stop"]["axes"][name]["rest_position"].get<double>(),
                  axis.value("unit", "unit").c_str());
    text += item;
  }
  return text;
}

// Exactly one stderr line, beginning `prefix`, ending with the rest positions.
void ExpectStderrLine(const FaultRun& fault, const std::string& prefix) {
  const std::string& err = fault.run.err;
  EXPECT_EQ(err.rfind(prefix, 0), 0u) << "expected: " << prefix << "\ngot: " << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  const std::string tail = " (" + RestPositions(fault) + ")\n";
  EXPECT_TRUE(err.size() >= tail.size() && err.compare(err.size() - tail.size(), tail.size(), tail) == 0)
      << "expected the rest positions" << tail << "got: " << err;
}

// The controlled stop, from summary.json and trace.csv: every axis at rest where the summary says,
// none stopping in less than v^2/2a, the slowest to stop within a tick of it, and no setpoint
// step beyond one tick at v_max.
void ExpectControlledStop(const FaultRun& fault) {
  const json& stop = fault.files.summary["sim"]["stop"];
  const uint32_t tick_hz = fault.scenario["tick_hz"];
  const std::size_t last = fault.files.trace.rows.size() - 1;
  EXPECT_EQ(static_cast<double>(last) / tick_hz, stop["rest_s"].get<double>());
  double longest = -1;
  std::string slowest;
  for (std::size_t a = 0; a < fault.scenario["axes"].size(); ++a) {
    const json& axis = fault.scenario["axes"][a];
    const std::string name = axis["name"];
    const json& s = stop["axes"][name];
    const double counts_per_unit = axis["counts_per_unit"], a_max = axis["a_max"], v_max = axis["v_max"];
    EXPECT_EQ(TraceSetpoint(fault.files, last, a), s["rest_counts"].get<long long>()) << name;
    EXPECT_GE(s["distance"].get<double>(), s["v2_over_2a"].get<double>() - 1 / counts_per_unit) << name;
    const double stop_time = std::fabs(s["velocity"].get<double>()) / a_max;
    if (stop_time > longest) longest = stop_time, slowest = name;
    for (std::size_t row = 1; row <= last; ++row) {
      const long long step = TraceSetpoint(fault.files, row, a) - TraceSetpoint(fault.files, row - 1, a);
      ASSERT_LE(std::llabs(step), std::ceil(v_max * counts_per_unit / tick_hz) + 1) << name << " tick " << row;
    }
  }
  const json& s = stop["axes"][slowest];
  EXPECT_LE(s["distance"].get<double>(), s["v2_over_2a"].get<double>() + std::fabs(s["velocity"].get<double>()) / tick_hz +
                                             2 / fault.scenario["axes"][0]["counts_per_unit"].get<double>())
      << slowest << " took longer than it needed to stop";
  EXPECT_EQ(fault.files.trace.rows.back().back(), "stopped");
}

// The ticks before the request are the plan's; every file is consistent.
void ExpectConsistentUpTo(const FaultRun& fault) {
  const uint32_t tick_hz = fault.scenario["tick_hz"];
  const auto request = static_cast<std::size_t>(std::lround(fault.files.summary["sim"]["stop"]["request_s"].get<double>() * tick_hz));
  ExpectConsistentSimFiles(fault.scenario, fault.files, request);
}

TEST(SimFaults, EstopMidMoveStopsEveryAxisWithinItsAMax) {
  const FaultRun fault = SimulateWith(CameraSlider(), {{"at_s", 1.0}, {"type", "estop"}});
  ASSERT_EQ(fault.run.status, 3) << fault.run.out << fault.run.err;
  EXPECT_EQ(fault.files.summary["sim"]["outcome"], "stopped");
  EXPECT_EQ(fault.files.summary["sim"]["stop"]["cause"], "e-stop");
  ExpectStderrLine(fault, "glidepath: stopped: e-stop at 1.000 s: every axis at rest at ");
  ExpectControlledStop(fault);
  ExpectConsistentUpTo(fault);
  EXPECT_GT(fault.files.summary["sim"]["stop"]["rest_s"].get<double>(), 1.0);
}

// Issue 16 item 21: at 50 kHz the pan axis's 360 deg/s^2 at 100 counts/deg is 1.44e-5 counts per
// tick^2, below the 2^16 raw the stop once refused (exit 5, no stop); it stops under control.
TEST(SimFaults, EstopAt50kHzStopsUnderControlWithinEveryAMax) {
  json scenario = CameraSlider();
  scenario["tick_hz"] = 50000;
  // The stop is the runtime's, whatever the plan: without the slide's shaper the plan is not
  // fitted again at every one of its 750 000 ticks (2 minutes under qemu-aarch64 with it).
  scenario["axes"][0].erase("shaper");
  scenario["sim"].erase("stepper_axes");  // the slide as a servo, like the others
  scenario["sim"].erase("stepper");
  const FaultRun fault = SimulateWith(scenario, {{"at_s", 1.0}, {"type", "estop"}});
  ASSERT_EQ(fault.run.status, 3) << fault.run.out << fault.run.err;
  EXPECT_EQ(fault.files.summary["sim"]["outcome"], "stopped");
  ExpectStderrLine(fault, "glidepath: stopped: e-stop at 1.000 s: every axis at rest at ");
  ExpectControlledStop(fault);
  EXPECT_GT(fault.files.summary["sim"]["stop"]["rest_s"].get<double>(), 1.0);
}

TEST(SimFaults, EstopInADwellIsAtRestAtOnce) {
  const FaultRun fault = SimulateWith(CameraSlider(), {{"at_s", 2.5}, {"type", "estop"}});
  ASSERT_EQ(fault.run.status, 3) << fault.run.err;
  ExpectStderrLine(fault, "glidepath: stopped: e-stop at 2.500 s: every axis at rest at 2.500 s");
  ExpectControlledStop(fault);
  ExpectConsistentUpTo(fault);
  EXPECT_EQ(fault.files.summary["sim"]["trigger_pulses"], 1);
}

TEST(SimFaults, LimitSwitchNamesTheAxisAndStops) {
  const FaultRun fault = SimulateWith(CameraSlider(), {{"at_s", 4.0}, {"type", "limit"}, {"axis", "slide"}});
  ASSERT_EQ(fault.run.status, 3) << fault.run.err;
  ExpectStderrLine(fault, "glidepath: stopped: max limit switch on axis \"slide\" at 4.000 s: every axis at rest at ");
  ExpectControlledStop(fault);
  ExpectConsistentUpTo(fault);
}

TEST(SimFaults, DeadDriveEndsTheRunNamingTheAxisAndExitsFour) {
  const FaultRun fault = SimulateWith(CameraSlider(), {{"at_s", 1.0}, {"type", "drive_timeout"}, {"axis", "pan"}});
  ASSERT_EQ(fault.run.status, 4) << fault.run.err;
  EXPECT_EQ(fault.files.summary["sim"]["outcome"], "drive_failed");
  ExpectStderrLine(fault, "glidepath: failed: axis \"pan\": drive stopped answering (timeout) at 1.000 s; the other "
                          "axes came to a controlled stop at ");
  ExpectConsistentUpTo(fault);
}

TEST(SimFaults, DriveErrorCarriesTheDrivesMessageAndExitsFour) {
  const FaultRun fault = SimulateWith(
      CameraSlider(), {{"at_s", 5.5}, {"type", "drive_error"}, {"axis", "tilt"}, {"message", "E.21 overcurrent"}});
  ASSERT_EQ(fault.run.status, 4) << fault.run.err;
  ExpectStderrLine(fault, "glidepath: failed: axis \"tilt\": drive reports a fault: E.21 overcurrent at 5.500 s; the "
                          "other axes came to a controlled stop at ");
  ExpectConsistentUpTo(fault);
}

// A starved queue is no failure: the interpolator holds while it is empty, then the program goes
// on exactly where it was; without the held ticks, the trace is the plan's stream.
TEST(SimFaults, StarvedQueueHoldsThenResumesThePlan) {
  const FaultRun fault = SimulateWith(ManyPieceCircle(), {{"at_s", 0.5}, {"type", "starve"}, {"duration_s", 2.0}});
  ASSERT_EQ(fault.run.status, 0) << fault.run.err;
  EXPECT_EQ(fault.run.err, "");
  const SimFiles& files = fault.files;
  const uint64_t underrun = files.summary["sim"]["underrun_ticks"];
  EXPECT_GT(underrun, 100u);
  EXPECT_EQ(files.summary["sim"]["outcome"], "completed");
  EXPECT_EQ(files.trace.rows.size(), files.setpoints.rows.size() + underrun);
  ExpectConsistentSimFiles(fault.scenario, files, 500);
  std::size_t plan_tick = 0, held = 0;
  for (std::size_t row = 0; row < files.trace.rows.size(); ++row) {
    if (files.trace.rows[row].back() == "underrun") {
      ++held;
      for (std::size_t a = 0; a < 2; ++a) ASSERT_EQ(TraceSetpoint(files, row, a), TraceSetpoint(files, row - 1, a));
      continue;
    }
    for (std::size_t a = 0; a < 2; ++a) {
      ASSERT_EQ(TraceSetpoint(files, row, a), files.setpoints.Integer(plan_tick, 2 + a)) << "trace row " << row;
    }
    ++plan_tick;
  }
  EXPECT_EQ(held, underrun);
  EXPECT_EQ(plan_tick, files.setpoints.rows.size());
}

// Faults that cannot be scripted are bad input: exit 2 naming the field, nothing written.
TEST(SimFaults, RefusesFaultsThatCannotHappen) {
  struct Case {
    json fault;
    const char* pointer;
  };
  const Case cases[] = {
      {{{"at_s", 1.0}, {"type", "earthquake"}}, "/faults/0/type"},
      {{{"at_s", -1.0}, {"type", "estop"}}, "/faults/0/at_s"},
      {{{"at_s", 99.0}, {"type", "estop"}}, "/faults/0/at_s"},
      {{{"at_s", 1.0}, {"type", "limit"}, {"axis", "zoom"}}, "/faults/0/axis"},
      {{{"at_s", 1.0}, {"type", "drive_timeout"}, {"axis", "slide"}}, "/faults/0/axis"},  // a stepper
      {{{"at_s", 1.0}, {"type", "estop"}, {"axis", "pan"}}, "/faults/0/axis"},
  };
  for (const Case& c : cases) {
    const FaultRun fault = SimulateWith(CameraSlider(), c.fault);
    const std::string file = (TestWorkDir("sim_cli_test_work") / "scenario.json").string();
    EXPECT_EQ(fault.run.status, 2) << c.fault.dump();
    EXPECT_EQ(fault.run.err.rfind("glidepath: error: " + file + ": " + c.pointer + ": ", 0), 0u) << fault.run.err;
    EXPECT_FALSE(fs::exists(TestWorkDir("sim_cli_test_work") / "out" / "summary.json")) << c.fault.dump();
  }
}

}  // namespace
}  // namespace glidepath::cli_testing
