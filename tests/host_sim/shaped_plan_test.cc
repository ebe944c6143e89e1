// Shaped scenarios planned end to end: the core's stream from the segments moves of plan.bin
// against an impulse sum computed here, the limits, the triggers at rest, and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "glidepath/common/input_error.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/shaped_program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/shaping/shaper.h"

namespace glidepath::host {
namespace {

// Three axes, curved: a bezier out (eased) with a dwell and a trigger pulse, a catmull-rom on to
// a flowing pair of optimal moves, then a trapezoid polyline back. SHAPER_X and SHAPER_Y are
// replaced by each test.
const char* const kShapedScenario = R"({
  "tick_hz": 1000,
  "axes": [{"name": "x", "unit": "mm", "counts_per_unit": 100, "v_max": 400, "a_max": 4000, SHAPER_X},
           {"name": "y", "unit": "mm", "counts_per_unit": 100, "v_max": 400, "a_max": 4000, SHAPER_Y},
           {"name": "z", "unit": "mm", "counts_per_unit": 50, "v_max": 200, "a_max": 3000}],
  "moves": [
    {"path": {"type": "bezier", "points": [[0, 0, 0], [40, 0, 5], [60, 30, 5], [100, 40, 10]]},
     "profile": {"type": "ease", "k1": 0.2, "k2": 0.8, "duration_s": 0.6}, "dwell_s": 0.4, "trigger_pulse_s": 0.05},
    {"path": {"type": "catmull-rom", "points": [[100, 40, 10], [120, 70, 4], [80, 90, 0]]},
     "profile": {"type": "optimal"}},
    {"path": {"type": "polyline", "points": [[80, 90, 0], [60, 60, 2]]}, "profile": {"type": "optimal"}, "dwell_s": 0.01},
    {"path": {"type": "polyline", "points": [[60, 60, 2], [30, 80, 0], [0, 0, 0]]},
     "profile": {"type": "trapezoid", "v_max": 300, "a_max": 3000, "fit": true}}]})";

std::string ShaperJson(ShaperType type, double freq_hz, double zeta) {
  return std::string(R"("shaper": {"type": ")") + ShaperTypeName(type) + R"(", "freq_hz": )" + std::to_string(freq_hz) +
         R"(, "damping_ratio": )" + std::to_string(zeta) + "}";
}

Scenario ShapedScenario(ShaperType type) {
  std::string text = kShapedScenario;
  text.replace(text.find("SHAPER_X"), 8, ShaperJson(type, 18, 0.1));
  text.replace(text.find("SHAPER_Y"), 8, ShaperJson(type, 31, 0.0));
  return ParseScenario(text, "shaped.json");
}

// x(t) of the unshaped program, found by walking its moves (held before 0 and after the end).
Point PlainPositionAt(const Program& plain, double tick) {
  const PlannedMove* current = &plain.moves.front();
  for (const PlannedMove& move : plain.moves) {
    if (static_cast<double>(move.start_tick) <= tick) current = &move;
  }
  const double tau = (tick - static_cast<double>(current->start_tick)) / current->ticks;
  return current->reference->At(std::clamp(tau, 0.0, 1.0)).position;
}

// sum A_i x(t - T_i) / sum A_i on one axis, x the unshaped program's.
double ImpulseSum(const Program& plain, const Shaper& shaper, std::size_t axis, double tick) {
  double sum = 0;
  for (std::size_t i = 0; i < shaper.amplitudes.size(); ++i) {
    sum += shaper.amplitudes[i] * PlainPositionAt(plain, tick - shaper.times_s[i] * plain.tick_hz)[axis];
  }
  return sum / shaper.AmplitudeSum();
}

// For every shaper type: every tick of the core's stream from plan.bin within 0.5 +
// tolerance_counts of the impulse sum, the program T_n longer, the trigger firing at rest.
TEST(ShapedPlan, TheCoresStreamIsTheImpulseSumForEveryShaperType) {
  for (const ShaperType type : kShaperTypes) {
    const Scenario scenario = ShapedScenario(type);
    const Program program = PlanScenario(scenario);
    const Program plain = PlanScenario(WithoutShapers(scenario));
    const Shaper on_x = MakeShaper(*scenario.axes[0].shaper), on_y = MakeShaper(*scenario.axes[1].shaper);
    const double settle_s = std::max(on_x.duration_s(), on_y.duration_s());
    ASSERT_EQ(program.last_tick, plain.last_tick + static_cast<uint64_t>(std::ceil(settle_s * 1000))) << ShaperTypeName(type);
    ASSERT_EQ(program.moves.size(), plain.moves.size());
    const double bound = 0.5 + program.tolerance_counts;
    Stream stream(program.blob, "plan.bin");
    std::vector<AxisSetpoint> out;
    uint64_t trigger_ticks = 0;
    for (uint64_t tick = 0; tick <= stream.last_tick(); ++tick) {
      const TickInfo info = stream.Tick(out);
      const double t = static_cast<double>(tick);
      const double expected[3] = {ImpulseSum(plain, on_x, 0, t), ImpulseSum(plain, on_y, 1, t), PlainPositionAt(plain, t)[2]};
      for (std::size_t a = 0; a < 3; ++a) {
        ASSERT_LE(std::fabs(out[a].position - expected[a] * program.counts_per_unit[a]), bound + 1e-6)
            << ShaperTypeName(type) << " axis " << a << " tick " << tick;
      }
      if (info.trigger) {
        ++trigger_ticks;
        // At rest: the impulse sum a tick earlier is the same point.
        EXPECT_NEAR(ImpulseSum(plain, on_x, 0, t - 1), expected[0], 1e-9) << ShaperTypeName(type) << " tick " << tick;
        EXPECT_NEAR(ImpulseSum(plain, on_y, 1, t - 1), expected[1], 1e-9) << ShaperTypeName(type) << " tick " << tick;
      }
    }
    EXPECT_EQ(trigger_ticks, plain.moves[0].trigger_ticks);
    EXPECT_LE(program.certification.max_deviation_counts, bound);
    // The figures report.json gives: T_n, and a shaped peak acceleration no larger than unshaped.
    ASSERT_EQ(program.shaping.size(), 3u);
    EXPECT_DOUBLE_EQ(program.shaping[0].added_duration_s, on_x.duration_s());
    EXPECT_DOUBLE_EQ(program.shaping[1].added_duration_s, on_y.duration_s());
    EXPECT_EQ(program.shaping[2].added_duration_s, 0.0);
    for (std::size_t a = 0; a < 2; ++a) {
      EXPECT_LT(program.shaping[a].peak_acceleration_shaped, program.shaping[a].peak_acceleration) << ShaperTypeName(type);
    }
  }
}

// One shaped plan's stream, hashed: the segments moves give the same setpoints on every machine
// and every run (this hash is the plan's, from its certification run).
TEST(ShapedPlan, StreamHashIsFixed) {
  const Scenario scenario = ShapedScenario(ShaperType::kEi);
  const Program program = PlanScenario(scenario);
  EXPECT_EQ(program.certification.stream_fnv1a64, "4a6771a7bbfb6f61");
  EXPECT_EQ(PlanScenario(scenario).blob, program.blob);
}

// The shaper a comparison passes replaces the scenario's own; none at all plans as unshaped.
TEST(ShapedPlan, PlanWithShapersTakesTheShapersGiven) {
  const Scenario scenario = ShapedScenario(ShaperType::kZv);
  const Program zvd = PlanWithShapers(scenario, {ShaperSpec{ShaperType::kZvd, 18, 0.1}, std::nullopt, std::nullopt});
  EXPECT_DOUBLE_EQ(zvd.shaping[0].added_duration_s, MakeShaper({ShaperType::kZvd, 18, 0.1}).duration_s());
  EXPECT_EQ(zvd.shaping[1].added_duration_s, 0.0);
  EXPECT_FALSE(zvd.axes[1].shaper);
  const Program none = PlanWithShapers(scenario, {std::nullopt, std::nullopt, std::nullopt});
  EXPECT_EQ(none.blob, PlanScenario(WithoutShapers(scenario)).blob);
  EXPECT_TRUE(none.shaping.empty());
  EXPECT_THROW(PlanWithShapers(scenario, {std::nullopt}), std::invalid_argument);
}

// A dwell that a trigger pulse needs but the slowest shaper's settling takes: refused at the
// move's dwell_s, naming both (the scenario parser checks this in seconds, the planner in ticks).
TEST(ShapedPlan, ATriggerThatTheShapedMotionWouldNotLetSettleIsRefused) {
  const Scenario scenario = ShapedScenario(ShaperType::kZv);
  try {
    PlanWithShapers(scenario, {ShaperSpec{ShaperType::kThreeHumpEi, 2, 0.1}, std::nullopt, std::nullopt});
    ADD_FAILURE() << "planned";
  } catch (const InputError& error) {
    EXPECT_EQ(error.pointer(), "/moves/0/dwell_s");
    EXPECT_NE(std::string(error.what()).find("trigger pulse"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace glidepath::host
