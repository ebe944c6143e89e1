// planner/ limits: violations name the move, axis, time and value; "fit" stretches a move to the
// shortest duration that keeps every axis within its limits (corners and rest ends included).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/common/input_error.h"

namespace glidepath::host {
namespace {

using nlohmann::json;

json OneMove(const json& points, const json& profile, const json& axis_limits) {
  json x = {{"name", "x"}, {"unit", "mm"}, {"counts_per_unit", 100}};
  json y = {{"name", "y"}, {"unit", "mm"}, {"counts_per_unit", 100}};
  for (auto it = axis_limits.begin(); it != axis_limits.end(); ++it) x[it.key()] = it.value();
  return {{"tick_hz", 1000}, {"axes", {x, y}}, {"moves", {{{"path", {{"type", "polyline"}, {"points", points}}}, {"profile", profile}}}}};
}

Program Plan(const json& scenario) { return PlanScenario(ParseScenario(scenario.dump(), "limits.json")); }

std::string ErrorOf(const json& scenario, std::string* pointer) {
  try {
    Plan(scenario);
  } catch (const InputError& e) {
    *pointer = e.pointer();
    return e.message();
  }
  return "";
}

TEST(PlanLimits, VelocityViolationIsNamedAndFitStretchesToTheShortest) {
  const double k1 = 0.25, k2 = 0.75, length = 100, v_max = 20;
  const json line = json::array({{0, 0}, {100, 0}});
  json profile = {{"type", "ease"}, {"k1", k1}, {"k2", k2}, {"duration_s", 1.0}};
  std::string pointer;
  const std::string message = ErrorOf(OneMove(line, profile, {{"v_max", v_max}}), &pointer);
  EXPECT_EQ(pointer, "/moves/0/profile");
  for (const char* word : {"move 0", "axis \"x\"", "velocity", "v_max 20", "t = "}) {
    EXPECT_NE(message.find(word), std::string::npos) << word << " in: " << message;
  }
  profile["fit"] = true;
  const Program program = Plan(OneMove(line, profile, {{"v_max", v_max}}));
  const double f = 2 * k1 / M_PI + (k2 - k1) + 2 * (1 - k2) / M_PI;
  const double shortest = length / (f * v_max);  // the plateau speed is L / (f T)
  const PlannedMove& move = program.moves[0];
  EXPECT_TRUE(move.stretched);
  ASSERT_EQ(program.notes.size(), 1u);
  EXPECT_LE(move.max_velocity[0], v_max * (1 + 1e-9));
  EXPECT_GE(move.duration_s(), shortest - 1e-3);
  EXPECT_LE(move.duration_s(), shortest + 2e-3);
}

TEST(PlanLimits, MessagesSayTheirNumbersAndTheRealCause) {
  const json line = json::array({{0, 0}, {100, 0}});
  json profile = {{"type", "constant"}, {"duration_s", 1.0}, {"fit", true}};
  std::string pointer;
  // No stretch can meet 1e-9 mm/s: the cause is the longest move there is, and the numbers differ.
  std::string message = ErrorOf(OneMove(line, profile, {{"v_max", 1e-9}}), &pointer);
  EXPECT_EQ(pointer, "/moves/0/profile");
  EXPECT_NE(message.find("exceeds v_max 1e-09 mm/s even at the longest duration a move may have (2147483647 "
                         "ticks, 2147483.647 s at 1000 Hz)"),
            std::string::npos) << message;
  EXPECT_EQ(message.find("even after stretching"), std::string::npos) << message;
  // Without "fit" the limit is said as given, not rounded onto the value.
  profile = {{"type", "constant"}, {"duration_s", 1.0}};
  message = ErrorOf(OneMove(line, profile, {{"v_max", 99.999999}}), &pointer);
  EXPECT_NE(message.find("exceeds v_max 99.999999 mm/s"), std::string::npos) << message;  // %.6g: "100"
}

// Issue 16 item 21: a limit finer than the plan's 2^-32 counts per tick^2 would round to 0, which
// the plan reads as "unlimited"; it becomes the smallest representable one, and the planner says so.
TEST(PlanLimits, ALimitBelowThePlansResolutionIsTheSmallestItHoldsAndIsSaid) {
  json scenario = OneMove(json::array({{0, 0}, {100, 0}}), {{"type", "constant"}, {"duration_s", 2.0}}, json::object());
  scenario["axes"][1]["a_max"] = 1e-9;  // y does not move; 1e-13 counts per tick^2 is 0.0004 raw
  const Program program = Plan(scenario);
  ASSERT_EQ(program.notes.size(), 1u);
  EXPECT_NE(program.notes[0].find("axis \"y\": a_max is below the plan's resolution"), std::string::npos) << program.notes[0];
  EXPECT_NE(program.notes[0].find("a controlled stop brakes at that"), std::string::npos) << program.notes[0];
  const std::size_t at = 48 + 24 + 16;  // axis 1's a_max
  int64_t raw = 0;
  for (int i = 7; i >= 0; --i) raw = raw * 256 + program.blob[at + static_cast<std::size_t>(i)];
  EXPECT_EQ(raw, 1);
}

TEST(PlanLimits, AccelerationAndCornerSteps) {
  // accel profile on a line: a = v0 L / (t1 T^2) with v0 = 2 / (1 + t2 - t1).
  const double t1 = 0.2, t2 = 0.8, length = 100, a_max = 500;
  const json line = json::array({{0, 0}, {100, 0}});
  json profile = {{"type", "accel"}, {"t1", t1}, {"t2", t2}, {"duration_s", 0.5}, {"fit", true}};
  const Program program = Plan(OneMove(line, profile, {{"a_max", a_max}}));
  const double v0 = 2 / (1 + t2 - t1);
  const double shortest = std::sqrt(v0 * length / (t1 * a_max));
  EXPECT_LE(program.moves[0].max_acceleration[0], a_max * (1 + 1e-9));
  EXPECT_NEAR(program.moves[0].duration_s(), shortest, 3e-3);

  // A right-angle corner crossed at speed: the x velocity drops to 0 within one tick.
  const json corner = json::array({{0, 0}, {50, 0}, {50, 50}});
  json eased = {{"type", "ease"}, {"k1", 0.3}, {"k2", 0.7}, {"duration_s", 2.0}};
  std::string pointer;
  const std::string message = ErrorOf(OneMove(corner, eased, {{"a_max", 5000}}), &pointer);
  EXPECT_EQ(pointer, "/moves/0/profile");
  EXPECT_NE(message.find("corner between pieces 0 and 1"), std::string::npos) << message;
  eased["fit"] = true;
  const Program fitted = Plan(OneMove(corner, eased, {{"a_max", 5000}}));
  EXPECT_TRUE(fitted.moves[0].stretched);
  EXPECT_LE(fitted.moves[0].max_acceleration[0], 5000 * (1 + 1e-9));
}

TEST(PlanLimits, PositionRangeCannotBeFitted) {
  const json line = json::array({{0, 0}, {100, 0}});
  const json profile = {{"type", "constant"}, {"duration_s", 1.0}, {"fit", true}};
  std::string pointer;
  const std::string message = ErrorOf(OneMove(line, profile, {{"max", 80}}), &pointer);
  EXPECT_EQ(pointer, "/moves/0/path");
  EXPECT_NE(message.find("position"), std::string::npos) << message;
  EXPECT_NE(message.find("max 80"), std::string::npos) << message;
}

TEST(PlanLimits, StartAtSpeedCountsAsAStep) {
  // The constant profile starts at full speed from rest: a velocity step of L / T in one tick.
  const json line = json::array({{0, 0}, {10, 0}});
  const json profile = {{"type", "constant"}, {"duration_s", 1.0}};
  std::string pointer;
  const std::string message = ErrorOf(OneMove(line, profile, {{"a_max", 1000}}), &pointer);
  EXPECT_EQ(pointer, "/moves/0/profile");
  EXPECT_NE(message.find("at the start of the move"), std::string::npos) << message;
}

}  // namespace
}  // namespace glidepath::host
