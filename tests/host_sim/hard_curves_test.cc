// Hard curves: what the planner cannot tabulate it refuses quickly and clearly (a bounded search).
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/drivers/input_error.h"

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

}  // namespace
}  // namespace glidepath::host
