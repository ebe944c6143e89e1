// Hard curves through the binary: curves that used to be refused plan and certify across the
// resolutions the issue named (a chain of pieces from 1e-3 to 1e3 units; near-cusps).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace glidepath::cli_testing;

fs::path Work() { return TestWorkDir("hard_curves_cli_work"); }

json TwoAxes(double counts_per_unit) {
  json axes = json::array();
  for (const char* name : {"x", "y"})
    axes.push_back({{"name", name}, {"counts_per_unit", counts_per_unit}});
  return axes;
}

// Plans `scenario` and expects it certified: exit 0 and report.json's figure within its bound.
void ExpectCertified(const json& scenario, const std::string& name) {
  const fs::path file = WriteText(Work() / (name + ".json"), scenario.dump());
  const fs::path dir = Work() / name;
  fs::remove_all(dir);
  const CliRun run = RunGlidepath("plan " + file.string() + " -o " + dir.string(), Work());
  ASSERT_EQ(run.status, 0) << name << ": " << run.err;
  const json certified = json::parse(Slurp(dir / "report.json"))["certified"];
  EXPECT_LE(certified["max_deviation_counts"].get<double>(),
            certified["bound_counts"].get<double>())
      << name;
  EXPECT_EQ(certified["ticks_checked"], json::parse(Slurp(dir / "report.json"))["ticks"]) << name;
}

// x of a straight chain of pieces 1e-3, 3e-3, 1e-2 .. 1e3 units long (13 pieces, 1444.444 in all).
std::vector<double> GeometricChainX() {
  std::vector<double> x = {0};
  for (double length = 1e-3; length <= 1e3 * 1.0001; length *= 10) {
    for (const double step : {length, 3 * length}) {
      if (step <= 1e3 * 1.0001) x.push_back(x.back() + step);
    }
  }
  return x;
}

// The chain at constant speed in `duration_s`, its tiny pieces first (or last when `reversed`).
json GeometricChain(double counts_per_unit, double duration_s, bool reversed,
                    uint32_t tick_hz = 1000) {
  const std::vector<double> x = GeometricChainX();
  json points = json::array();
  for (const double xi : x) points.push_back({reversed ? x.back() - xi : xi, 0});
  if (reversed) std::reverse(points.begin(), points.end());
  return {{"tick_hz", tick_hz},
          {"axes", TwoAxes(counts_per_unit)},
          {"moves",
           {{{"path", {{"type", "polyline"}, {"points", points}}},
             {"profile", {{"type", "constant"}, {"duration_s", duration_s}}}}}}};
}

TEST(HardCurvesCli, AChainFromAThousandthToAThousandUnitsPlansAtEveryResolution) {
  // At 72 units/s the 1e-3 piece passes in 1/72 of a tick: 72 units of the core's piece parameter
  // per tick, past the Q62 rate's 2 (refused with "cannot tabulate ... split the piece", then with
  // "crossed in less than half a tick"). Each piece alone planned.
  for (const double counts_per_unit : {1000.0, 2000.0, 5000.0, 10000.0}) {
    for (const bool reversed : {false, true}) {
      const std::string name = "chain_" + std::to_string(static_cast<int>(counts_per_unit)) +
                               (reversed ? "_reversed" : "");
      ExpectCertified(GeometricChain(counts_per_unit, 20, reversed), name);
    }
  }
}

TEST(HardCurvesCli, AChainCrossedInSeventySixTicksSimulatesToItsEnd) {
  // 50 Hz, 1.5 s: about 19,000 units of the piece parameter per tick at the start (a Q48 rate).
  const fs::path file =
      WriteText(Work() / "fast_chain.json", GeometricChain(10000, 1.5, false, 50).dump());
  const fs::path dir = Work() / "fast_chain";
  fs::remove_all(dir);
  const CliRun run = RunGlidepath(
      "sim " + file.string() + " -o " + dir.string() + " --outputs setpoints,summary", Work());
  ASSERT_EQ(run.status, 0) << run.err;
  const json summary = json::parse(Slurp(dir / "summary.json"));
  EXPECT_EQ(summary["ticks"], 76);
  EXPECT_LE(summary["max_deviation_counts"].get<double>(), 0.75);
  std::istringstream csv(Slurp(dir / "setpoints.csv"));
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  EXPECT_EQ(last, "75,1.500000,14444440,0") << "the chain's end at 1e4 counts per unit";
}

// A planar Bezier with a cusp at u = 1/2, broken by lifting its third control point by `lift`.
json BezierCusp(double counts_per_unit, double lift) {
  return {{"tick_hz", 1000},
          {"axes", TwoAxes(counts_per_unit)},
          {"moves",
           {{{"path", {{"type", "bezier"}, {"points", {{0, 0}, {1, 1}, {0, 1 + lift}, {1, 0}}}}},
             {"profile", {{"type", "ease"}, {"k1", 0.2}, {"k2", 0.8}, {"duration_s", 5}}}}}}};
}

TEST(HardCurvesCli, NearCuspsPlanLikeTheExactCuspFrom1e5To1e6CountsPerUnit) {
  // Speed 1e-6 of the mean (lift 2e-6) and a cusp broken by 1e-9 were once refused from 1e5 counts
  // per unit while the exact cusp planned at 1e6; they plan today, and this guards that.
  for (const double counts_per_unit : {1e5, 3e5, 1e6}) {
    for (const double lift : {0.0, 2e-6, 1e-9}) {
      std::ostringstream name;
      name << "cusp_" << counts_per_unit << "_" << lift;
      ExpectCertified(BezierCusp(counts_per_unit, lift), name.str());
    }
  }
}

}  // namespace
