// Hard curves: what the planner cannot tabulate it refuses quickly and clearly (a bounded search).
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

// A straight chain of pieces 1e-3, 3e-3, 1e-2 .. 1e3 units long (1444.444 in all), in `duration_s`.
json GeometricChain(double counts_per_unit, double duration_s) {
  json points = json::array({{0, 0}});
  double x = 0;
  for (double length = 1e-3; length <= 1e3 * 1.0001; length *= 10) {
    for (double step : {length, 3 * length}) {
      if (step > 1e3 * 1.0001) break;
      x += step;
      points.push_back({x, 0});
    }
  }
  json axes = json::array();
  for (const char* name : {"x", "y"}) axes.push_back({{"name", name}, {"counts_per_unit", counts_per_unit}});
  return {{"tick_hz", 1000},
          {"axes", axes},
          {"moves", {{{"path", {{"type", "polyline"}, {"points", points}}},
                      {"profile", {{"type", "constant"}, {"duration_s", duration_s}}}}}}};
}

TEST(HardCurves, APieceCrossedInUnderHalfATickIsNamedNotRetabulated) {
  // The 1e-3 piece passes in 1/72 of a tick at 20 s: the core's du per tick (below 2) overflows.
  // This used to retabulate five times and then blame the table ("split the piece").
  for (const double counts_per_unit : {1000.0, 10000.0}) {
    try {
      PlanScenario(ParseScenario(GeometricChain(counts_per_unit, 20).dump(), "chain.json"));
      FAIL() << "planned";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), "/moves/0/path");
      EXPECT_NE(e.message().find("the core cannot sample the move at its tick 0 (overflow): a piece of the path is "
                                 "crossed in less than half a tick"),
                std::string::npos)
          << e.message();
    }
  }
}

}  // namespace
}  // namespace glidepath::host
