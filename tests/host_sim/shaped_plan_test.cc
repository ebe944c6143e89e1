// Shaped scenarios planned end to end (paths with every profile, keyframes, G-code): the core's
// stream from the segments moves of plan.bin against an impulse sum computed here, the limits,
// the triggers at rest, and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/host/gcode/gcode_scenario.h"
#include "glidepath/host/gcode/machine.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/shaped_program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/shaping/shaper.h"
#include "test_files.h"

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

// The shapers of a scenario's axes, made (nullopt where an axis has none).
std::vector<std::optional<Shaper>> ShapersMade(const Scenario& scenario) {
  std::vector<std::optional<Shaper>> made;
  for (const std::optional<ShaperSpec>& spec : ShapersOf(scenario)) {
    made.push_back(spec ? std::optional<Shaper>(MakeShaper(*spec)) : std::nullopt);
  }
  return made;
}

// The expected position of axis a at `tick`: the impulse sum under its shaper, or x itself.
double ExpectedAt(const Program& plain, const std::optional<Shaper>& shaper, std::size_t axis, double tick) {
  return shaper ? ImpulseSum(plain, *shaper, axis, tick) : PlainPositionAt(plain, tick)[axis];
}

// Every tick of the core's stream from `program`'s plan.bin within 0.5 + tolerance_counts of
// the impulse sum of `plain` (the same scenario planned unshaped) under `shapers`; a trigger
// only where every axis's impulse sum is at rest. Returns the ticks the trigger was on.
uint64_t ExpectStreamIsImpulseSum(const Program& program, const Program& plain,
                                  const std::vector<std::optional<Shaper>>& shapers, const std::string& what) {
  const double bound = 0.5 + program.tolerance_counts;
  Stream stream(program.blob, "plan.bin");
  std::vector<AxisSetpoint> out;
  uint64_t trigger_ticks = 0;
  for (uint64_t tick = 0; tick <= stream.last_tick(); ++tick) {
    const TickInfo info = stream.Tick(out);
    const double t = static_cast<double>(tick);
    for (std::size_t a = 0; a < shapers.size(); ++a) {
      const double expected = ExpectedAt(plain, shapers[a], a, t);
      if (std::fabs(out[a].position - expected * program.counts_per_unit[a]) > bound + 1e-6) {
        ADD_FAILURE() << what << " axis " << a << " tick " << tick << ": " << out[a].position << " counts, expected "
                      << expected * program.counts_per_unit[a];
        return trigger_ticks;
      }
      // At rest: the impulse sum a tick earlier is the same point.
      if (info.trigger) {
        EXPECT_NEAR(ExpectedAt(plain, shapers[a], a, t - 1), expected, 1e-9) << what << " tick " << tick;
      }
    }
    if (info.trigger) ++trigger_ticks;
  }
  EXPECT_LE(program.certification.max_deviation_counts, bound) << what;
  return trigger_ticks;
}

// The slowest axis's T_n in ticks, rounded up: what shaping adds to the program.
uint64_t SettleTicks(const std::vector<std::optional<Shaper>>& shapers, uint32_t tick_hz) {
  double settle_s = 0;
  for (const std::optional<Shaper>& shaper : shapers) {
    if (shaper) settle_s = std::max(settle_s, shaper->duration_s());
  }
  return static_cast<uint64_t>(std::ceil(settle_s * tick_hz));
}

// For every shaper type: every tick of the core's stream from plan.bin within 0.5 +
// tolerance_counts of the impulse sum, the program T_n longer, the trigger firing at rest.
TEST(ShapedPlan, TheCoresStreamIsTheImpulseSumForEveryShaperType) {
  for (const ShaperType type : kShaperTypes) {
    const Scenario scenario = ShapedScenario(type);
    const Program program = PlanScenario(scenario);
    const Program plain = PlanScenario(WithoutShapers(scenario));
    const std::vector<std::optional<Shaper>> shapers = ShapersMade(scenario);
    ASSERT_EQ(program.last_tick, plain.last_tick + SettleTicks(shapers, 1000)) << ShaperTypeName(type);
    ASSERT_EQ(program.moves.size(), plain.moves.size());
    EXPECT_EQ(ExpectStreamIsImpulseSum(program, plain, shapers, ShaperTypeName(type)), plain.moves[0].trigger_ticks);
    // The figures report.json gives: T_n, and a shaped peak acceleration no larger than unshaped.
    ASSERT_EQ(program.shaping.size(), 3u);
    EXPECT_DOUBLE_EQ(program.shaping[0].added_duration_s, shapers[0]->duration_s());
    EXPECT_DOUBLE_EQ(program.shaping[1].added_duration_s, shapers[1]->duration_s());
    EXPECT_EQ(program.shaping[2].added_duration_s, 0.0);
    for (std::size_t a = 0; a < 2; ++a) {
      EXPECT_LT(program.shaping[a].peak_acceleration_shaped, program.shaping[a].peak_acceleration) << ShaperTypeName(type);
    }
  }
}

// A keyframed camera move (a held keyframe, a photo at the end) with an MZV shaper on the slide
// and a two-hump EI on the pan: the core's stream is the impulse sum of the unshaped keyframes.
TEST(ShapedPlan, AShapedKeyframesMoveIsTheImpulseSum) {
  const Scenario scenario = ParseScenario(R"({
    "tick_hz": 1000,
    "axes": [{"name": "slide", "unit": "mm", "counts_per_unit": 80, "min": 0, "max": 400, "v_max": 250, "a_max": 1500,
              "shaper": {"type": "mzv", "freq_hz": 15, "damping_ratio": 0.05}},
             {"name": "pan", "unit": "deg", "counts_per_unit": 100, "min": -180, "max": 180, "v_max": 90, "a_max": 360,
              "shaper": {"type": "2hump_ei", "freq_hz": 11}},
             {"name": "tilt", "unit": "deg", "counts_per_unit": 100, "min": -30, "max": 30, "v_max": 60, "a_max": 240}],
    "moves": [{"keyframes": [{"t_s": 0, "at": [0, 0, 0]}, {"t_s": 1, "at": [90, 20, -4]},
                             {"t_s": 2, "at": [160, 30, -6], "hold": true}, {"t_s": 3.5, "at": [250, 10, 0]}],
               "path": "catmull-rom", "dwell_s": 0.3, "trigger_pulse_s": 0.05}]})",
                                          "keyframes.json");
  const Program program = PlanScenario(scenario);
  const Program plain = PlanScenario(WithoutShapers(scenario));
  const std::vector<std::optional<Shaper>> shapers = ShapersMade(scenario);
  ASSERT_EQ(program.last_tick, plain.last_tick + SettleTicks(shapers, 1000));
  ASSERT_GT(plain.moves.back().trigger_ticks, 0u);
  EXPECT_EQ(ExpectStreamIsImpulseSum(program, plain, shapers, "keyframes"), plain.moves.back().trigger_ticks);
  ASSERT_EQ(program.shaping.size(), 3u);
  EXPECT_DOUBLE_EQ(program.shaping[1].added_duration_s, shapers[1]->duration_s());
}

// A G-code program (rapid, a blended line into an arc, dwells with M240) on a machine file whose
// X and Y carry shapers: the machine passes them to the scenario, and the core's stream is the
// impulse sum of the program planned unshaped.
const char* const kShapedMachine = R"({"tick_hz": 1000,
 "axes": [
   {"name": "X", "unit": "mm", "counts_per_unit": 1000, "min": -200, "max": 200, "v_max": 200, "a_max": 2000,
    "shaper": {"type": "zv", "freq_hz": 25}},
   {"name": "Y", "unit": "mm", "counts_per_unit": 1000, "min": -200, "max": 200, "v_max": 200, "a_max": 2000,
    "shaper": {"type": "ei", "freq_hz": 30, "damping_ratio": 0.05}},
   {"name": "Z", "unit": "mm", "counts_per_unit": 1000, "min": -200, "max": 200, "v_max": 100, "a_max": 1000}]})";

TEST(ShapedPlan, AShapedGcodeProgramIsTheImpulseSum) {
  const Machine machine = ParseMachine(kShapedMachine, "shaped_machine.json", std::nullopt);
  ASSERT_TRUE(machine.scenario.axes[0].shaper && machine.scenario.axes[1].shaper);
  EXPECT_EQ(machine.scenario.axes[0].shaper->type, ShaperType::kZv);
  EXPECT_EQ(machine.scenario.axes[1].shaper->damping_ratio, 0.05);
  EXPECT_FALSE(machine.scenario.axes[2].shaper);
  const std::string file = WriteTestFile("shaped_plan_test", "shaped.ngc",
                                         "G21 G90\nG0 X10 Y5\nG4 P0.2\nM240\nG64 P0.01\nG1 X30 Y20 Z2 F3000\n"
                                         "G2 X50 Y20 R10\nG4 P0.1\nM240\nG0 X0 Y0 Z0\nM2\n");
  const Scenario scenario = ReadGcodeScenario(file, machine, false).scenario;
  const Program program = PlanScenario(scenario);
  const Program plain = PlanScenario(WithoutShapers(scenario));
  const std::vector<std::optional<Shaper>> shapers = ShapersMade(scenario);
  ASSERT_TRUE(shapers[0] && shapers[1]);
  ASSERT_EQ(program.last_tick, plain.last_tick + SettleTicks(shapers, 1000));
  uint64_t plain_trigger_ticks = 0;
  for (const PlannedMove& move : plain.moves) plain_trigger_ticks += move.trigger_ticks;
  ASSERT_GT(plain_trigger_ticks, 0u);
  EXPECT_EQ(ExpectStreamIsImpulseSum(program, plain, shapers, "gcode"), plain_trigger_ticks);
}

// A machine file's shaper is read as a scenario's: a bad one names its pointer in the machine.
TEST(ShapedPlan, AMachineFilesBadShaperNamesItsPointer) {
  std::string text = kShapedMachine;
  text.replace(text.find("\"ei\""), 4, "\"eii\"");
  try {
    ParseMachine(text, "shaped_machine.json", std::nullopt);
    ADD_FAILURE() << "parsed";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "shaped_machine.json");
    EXPECT_EQ(error.pointer(), "/axes/1/shaper/type");
  }
}

// M240 with no dwell of its own after a move, on the shaped machine: the pulse cannot wait for
// Y's EI shaper to settle; refused at the move's block, naming the axis and its shaper.
TEST(ShapedPlan, AGcodeTriggerTheShapersCannotSettleForIsRefusedAtItsBlock) {
  const Machine machine = ParseMachine(kShapedMachine, "shaped_machine.json", std::nullopt);
  const std::string file = WriteTestFile("shaped_plan_test", "short_dwell.ngc", "G21 G90\nG0 X10 Y5\n  G1 X20 F3000\nM240\nM2\n");
  try {
    ReadGcodeScenario(file, machine, false);
    ADD_FAILURE() << "read";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), file + ":3:3");
    EXPECT_NE(error.message().find("axis \"Y\"'s ei shaper"), std::string::npos) << error.message();
  }
}

// One shaped plan's stream, hashed: the segments moves give the same setpoints on every machine
// and every run (this hash is the plan's, from its certification run).
TEST(ShapedPlan, StreamHashIsFixed) {
  const Scenario scenario = ShapedScenario(ShaperType::kEi);
  const Program program = PlanScenario(scenario);
  EXPECT_EQ(program.certification.stream_fnv1a64, "77fa5f1de1d5ef30");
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
