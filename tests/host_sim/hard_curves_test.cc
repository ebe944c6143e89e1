// Hard curves: near-cusps plan; what the planner cannot tabulate or the core cannot sample it
// refuses quickly and clearly (a bounded search, no futile refinement).
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/common/input_error.h"

namespace glidepath::host {
namespace {

using nlohmann::json;

// An exact cusp in 3-D at u = 1/2: (t^2, t^3, 2 t^3) with t = u - 1/2, in cubic form.
json ThreeDCusp(double counts_per_unit) {
  const json piece = {{"a", {0, 1, 2}}, {"b", {1, -1.5, -3}}, {"c", {-1, 0.75, 1.5}}, {"d", {0.25, -0.125, -0.25}}};
  json axes = json::array();
  for (const char* name : {"x", "y", "z"}) axes.push_back({{"name", name}, {"counts_per_unit", counts_per_unit}});
  return {{"tick_hz", 1000},
          {"axes", axes},
          {"moves", {{{"path", {{"type", "cubic"}, {"pieces", {piece}}}},
                      {"profile", {{"type", "ease"}, {"k1", 0.2}, {"k2", 0.8}, {"duration_s", 5}}}}}}};
}

TEST(HardCurves, ACuspTooSharpForTheCoreIsRefusedByABoundedSearch) {
  // At 1e8 counts per unit the table's span halving used to run for more than five minutes.
  try {
    PlanScenario(ParseScenario(ThreeDCusp(1e8).dump(), "cusp.json"));
    FAIL() << "planned";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/moves/0/path");
    EXPECT_NE(e.message().find("piece 0 needs more than 524288 samples to tabulate"), std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("lower counts_per_unit or smooth the curve"), std::string::npos) << e.message();
  }
}

// A planar Bezier with a cusp at u = 1/2, broken by lifting its third control point by `lift`.
json BezierCusp(double counts_per_unit, double lift) {
  json axes = json::array();
  for (const char* name : {"x", "y"}) axes.push_back({{"name", name}, {"counts_per_unit", counts_per_unit}});
  return {{"tick_hz", 1000},
          {"axes", axes},
          {"moves", {{{"path", {{"type", "bezier"}, {"points", {{0, 0}, {1, 1}, {0, 1 + lift}, {1, 0}}}}},
                      {"profile", {{"type", "ease"}, {"k1", 0.2}, {"k2", 0.8}, {"duration_s", 5}}}}}}};
}

TEST(HardCurves, NearCuspsPlanLikeTheExactCusp) {
  // Speed 1e-6 of the mean (lift 2e-6) and a cusp broken by 1e-9: certified wherever the exact one is.
  for (const double counts_per_unit : {1e5, 1e6}) {
    for (const double lift : {0.0, 2e-6, 1e-9}) {
      const Program program = PlanScenario(ParseScenario(BezierCusp(counts_per_unit, lift).dump(), "cusp.json"));
      EXPECT_LE(program.certification.max_deviation_counts, program.certification.bound_counts)
          << counts_per_unit << " " << lift;
    }
  }
}

TEST(HardCurves, ASpeedBeyondTheCoresVelocityFormatIsNamedNotRetabulated) {
  // 2e9 counts in two ticks with a steep table: about 5e9 counts per tick at tau = 1/2, past the
  // core's 2^31. A finer table cannot help, so this is said at once. (A tiny piece crossed within
  // one tick used to be refused here too; it now plans: tests/cli/hard_curves_cli_test.cc.)
  const json scenario = {{"tick_hz", 1000},
                         {"axes", {{{"name", "x"}, {"counts_per_unit", 1}}}},
                         {"moves",
                          {{{"path", {{"type", "polyline"}, {"points", {{0}, {2e9}}}}},
                            {"profile",
                             {{"type", "table"},
                              {"points", {{0, 0}, {0.4, 0}, {0.6, 1}, {1, 1}}},
                              {"duration_s", 0.002}}}}}}};
  try {
    PlanScenario(ParseScenario(scenario.dump(), "fast.json"));
    FAIL() << "planned";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/moves/0");
    EXPECT_NE(
        e.message().find(
            "the core cannot sample the move at its tick 1 (overflow): a speed beyond the core's "
            "velocity format (2^31 counts per tick)"),
        std::string::npos)
        << e.message();
  }
}

}  // namespace
}  // namespace glidepath::host
