// Input shaping through the binary: `glidepath shaper`'s table, shaped `sim` runs against the
// ringing of a 20 Hz, zeta 0.05 load on a servo slide (issue 18's acceptance, end to end), and a
// shaped G-code machine.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;
using glidepath::cli_testing::CliRun;
using nlohmann::json;

fs::path Work() { return glidepath::cli_testing::TestWorkDir("shaper_cli_work"); }
CliRun Glidepath(const std::string& args) {
  return glidepath::cli_testing::RunGlidepath(args, Work());
}
fs::path Write(const std::string& name, const std::string& text) {
  return glidepath::cli_testing::WriteText(Work() / name, text);
}
using glidepath::cli_testing::Slurp;

// A fast out-and-back of a stiff servo slide whose carriage carries a 20 Hz, zeta 0.05 mode, a
// dwell after each move to watch it ring.
json RingingSlide() {
  return json::parse(R"({
    "tick_hz": 1000,
    "axes": [{"name": "x", "unit": "mm", "counts_per_unit": 1000, "min": -1, "max": 100,
      "v_max": 300, "a_max": 3000}],
    "moves": [{"path": {"type": "polyline", "points": [[0], [40]]},
      "profile": {"type": "trapezoid", "v_max": 300, "a_max": 3000},
               "dwell_s": 1.0, "trigger_pulse_s": 0.05},
              {"path": {"type": "polyline", "points": [[40], [0]]},
                "profile": {"type": "trapezoid", "v_max": 300, "a_max": 3000},
               "dwell_s": 1.0}],
    "sim": {"servo": {"natural_hz": 150, "damping": 0.9},
            "axes": {"x": {"resonance": {"freq_hz": 20, "damping": 0.05}}}}
  })");
}

// The largest residual vibration of axis x in a `sim` of `scenario`, in mm.
double SimulatedResidual(const json& scenario, const std::string& name) {
  const fs::path file = Write(name + ".json", scenario.dump());
  const fs::path dir = Work() / (name + "_out");
  fs::remove_all(dir);
  const CliRun run =
      Glidepath("sim " + file.string() + " -o " + dir.string() + " --outputs summary");
  EXPECT_EQ(run.status, 0) << run.err;
  if (run.status != 0) return -1;
  return json::parse(Slurp(dir / "summary.json"))["sim"]["axes"]["x"]["residual_vibration"]
      .get<double>();
}

// The table: every type, each planned, simulated and measured; ZV tuned to the mode leaves at
// most a tenth of the unshaped ringing, and lasts half a damped period longer.
TEST(ShaperCli, TheTableGivesEveryTypeAndZvLeavesATenthOfTheRinging) {
  const fs::path file = Write("ringing.json", RingingSlide().dump());
  const CliRun run = Glidepath("shaper " + file.string() + " --axis x --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json table = json::parse(run.out);
  ASSERT_EQ(table["shapers"].size(), 7u) << run.out;
  const json& none = table["shapers"][0];
  ASSERT_EQ(none["shaper"], "none");
  const double unshaped = none["residual_vibration"].get<double>();
  EXPECT_GT(unshaped, 0.05) << "the slide should ring after a 3000 mm/s^2 stop";
  for (const json& row : table["shapers"]) {
    ASSERT_FALSE(row.contains("refused")) << row;
    EXPECT_LE(row["peak_acceleration"].get<double>(), 3000 * 1.001) << row;
    EXPECT_LT(row["residual_vibration"].get<double>(),
              unshaped * (row["shaper"] == "none" ? 1.001 : 0.5))
        << row;
  }
  const json& zv = table["shapers"][1];
  ASSERT_EQ(zv["shaper"], "zv");
  EXPECT_LE(zv["residual_vibration"].get<double>(), 0.10 * unshaped) << zv;
  const double half_damped_period = 0.5 / (20 * std::sqrt(1 - 0.05 * 0.05));
  EXPECT_NEAR(zv["added_duration_s"].get<double>(), half_damped_period, 1e-9);
  EXPECT_NEAR(zv["duration_s"].get<double>() - none["duration_s"].get<double>(), 0.026,
              1e-9);  // ceil(T_n) ticks

  const CliRun text = Glidepath("shaper " + file.string() + " --axis x");
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* name : {"none", "zv ", "mzv", "zvd", "ei ", "2hump_ei", "3hump_ei"}) {
    EXPECT_NE(text.out.find(name), std::string::npos) << name << "\n" << text.out;
  }
}

// EI's robustness: tuned 20 % off the mode on either side it still leaves at most a tenth of the
// unshaped ringing, where ZV tuned as far off leaves much more.
TEST(ShaperCli, EiHoldsTheRingingDownAcrossTwentyPercentOfFrequencyError) {
  const double unshaped = SimulatedResidual(RingingSlide(), "unshaped");
  ASSERT_GT(unshaped, 0.05);
  for (double freq : {16.0, 20.0, 24.0}) {
    json scenario = RingingSlide();
    scenario["axes"][0]["shaper"] = {{"type", "ei"}, {"freq_hz", freq}, {"damping_ratio", 0.05}};
    EXPECT_LE(SimulatedResidual(scenario, "ei_" + std::to_string(static_cast<int>(freq))),
              0.10 * unshaped)
        << freq;
  }
  json detuned = RingingSlide();
  detuned["axes"][0]["shaper"] = {{"type", "zv"}, {"freq_hz", 16}, {"damping_ratio", 0.05}};
  EXPECT_GT(SimulatedResidual(detuned, "zv_16"), 0.2 * unshaped);
}

// An axis that is not there, and an axis without a resonance to tune to: exit 2, one line.
TEST(ShaperCli, AnUnknownAxisOrOneWithoutAResonanceIsRefused) {
  const fs::path file = Write("refused.json", RingingSlide().dump());
  CliRun run = Glidepath("shaper " + file.string() + " --axis y");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "glidepath: error: --axis: no axis is named \"y\" (the axes: x)\n");
  json still = RingingSlide();
  still["sim"].erase("axes");
  const fs::path quiet = Write("no_resonance.json", still.dump());
  run = Glidepath("shaper " + quiet.string() + " --axis x");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err.rfind("glidepath: error: " + quiet.string() + ": /sim/axes/x/resonance: ", 0),
            0u)
      << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

// G-code on a machine file whose axes carry shapers: `import` keeps them, `plan` shapes the
// program (report.json's shaping), and M240 straight after a move, with no dwell for the EI
// shaper on Y to settle in, is refused at the move's block: exit 2, FILE:LINE:COLUMN, no files.
TEST(ShaperCli, AShapedMachinesGcodeIsShapedAndATriggerItCannotSettleForIsRefused) {
  const fs::path machine = Write("shaped_machine.json", R"({"tick_hz": 1000, "axes": [
    {"name": "X", "unit": "mm", "counts_per_unit": 1000, "v_max": 200, "a_max": 2000,
      "shaper": {"type": "zv", "freq_hz": 25}},
    {"name": "Y", "unit": "mm", "counts_per_unit": 1000, "v_max": 200, "a_max": 2000,
      "shaper": {"type": "ei", "freq_hz": 30}}]})");
  const fs::path good =
      Write("shaped_ok.ngc", "G21 G90\nG0 X10 Y5\nG4 P0.1\nM240\nG1 X20 F3000\nM2\n");
  CliRun run = Glidepath("import " + good.string() + " --machine " + machine.string());
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(json::parse(run.out)["axes"][1]["shaper"]["type"], "ei");
  const fs::path dir = Work() / "shaped_gcode_out";
  fs::remove_all(dir);
  run =
      Glidepath("plan " + good.string() + " --machine " + machine.string() + " -o " + dir.string());
  ASSERT_EQ(run.status, 0) << run.err;
  const json shaping = json::parse(Slurp(dir / "report.json"))["shaping"];
  ASSERT_EQ(shaping.size(), 2u);
  EXPECT_EQ(shaping[1]["shaper"]["type"], "ei");
  EXPECT_GT(shaping[1]["added_duration_s"].get<double>(), 0.03);

  const fs::path bad = Write("shaped_short.ngc", "G21 G90\nG0 X10 Y5\n  G1 X20 F3000\nM240\nM2\n");
  const fs::path bad_dir = Work() / "shaped_short_out";
  fs::remove_all(bad_dir);
  run = Glidepath("plan " + bad.string() + " --machine " + machine.string() + " -o " +
                  bad_dir.string());
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err.rfind("glidepath: error: " + bad.string() + ":3:3: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find("trigger pulse"), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_FALSE(fs::exists(bad_dir));
}

}  // namespace
