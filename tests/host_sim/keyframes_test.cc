// keyframes/: a keyframed move passes through every keyframe on its tick, moves between them
// (rests only at the ends and at holds), keeps the axis limits or names the keyframe, and every
// bad keyframe is refused at its JSON pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/common/input_error.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json Slider(const json& keyframes) {
  return {{"tick_hz", 1000},
          {"axes",
           {{{"name", "slide"}, {"unit", "mm"}, {"counts_per_unit", 80}, {"v_max", 250}, {"a_max", 1500}},
            {{"name", "pan"}, {"unit", "deg"}, {"counts_per_unit", 100}, {"v_max", 90}, {"a_max", 360}}}},
          {"moves", {{{"keyframes", keyframes}}}}};
}

json Frames() {
  return json::array({{{"t_s", 0}, {"at", {0, 0}}},
                      {{"t_s", 2}, {"at", {150, 20}}},
                      {{"t_s", 3.5}, {"at", {260, 10}}, {"hold", true}},
                      {{"t_s", 6}, {"at", {400, -15}}}});
}

// Every keyframe's tick, streamed through the core from the plan blob, is at the keyframe's
// position within the certified bound (0.5 + tolerance_counts) on every axis.
void ExpectEveryKeyframeOnItsTick(const Scenario& scenario) {
  const Program program = PlanScenario(scenario);
  Stream stream(program.blob, scenario.file);
  std::vector<AxisSetpoint> setpoints;
  std::vector<std::vector<int32_t>> ticks;
  while (!stream.done()) {
    stream.Tick(setpoints);
    std::vector<int32_t> row;
    for (const AxisSetpoint& s : setpoints) row.push_back(s.position);
    ticks.push_back(row);
  }
  const double bound = 0.5 + scenario.tolerance_counts;
  int checked = 0;
  for (std::size_t m = 0; m < scenario.moves.size(); ++m) {
    for (const Keyframe& frame : scenario.moves[m].keyframes) {
      const uint64_t tick = program.moves[m].start_tick + frame.tick;
      EXPECT_EQ(frame.tick, static_cast<uint32_t>(std::llround(frame.t_s * program.tick_hz)));
      ASSERT_LT(tick, ticks.size());
      for (std::size_t a = 0; a < scenario.axes.size(); ++a) {
        const double want = frame.at[a] * scenario.axes[a].counts_per_unit;
        EXPECT_LE(std::fabs(ticks[tick][a] - want), bound)
            << "move " << m << " keyframe t_s " << frame.t_s << " axis " << a;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(Keyframes, EachKeyframesTickHasItsPosition) {
  ExpectEveryKeyframeOnItsTick(ParseScenario(Slider(Frames()).dump(), "k.json"));
  json linear = Slider(Frames());
  linear["moves"][0]["path"] = "linear";
  ExpectEveryKeyframeOnItsTick(ParseScenario(linear.dump(), "k.json"));
  // Times off the tick grid: the camera is there on round(t_s * tick_hz).
  json odd = Slider(Frames());
  odd["moves"][0]["keyframes"][1]["t_s"] = 2.0004;
  odd["moves"][0]["keyframes"][2]["t_s"] = 3.4996;
  ExpectEveryKeyframeOnItsTick(ParseScenario(odd.dump(), "k.json"));
  // --tick-hz: the keyframes fall on the ticks of the rate that runs them.
  const Scenario slow = ParseScenario(Slider(Frames()).dump(), "k.json", 250);
  EXPECT_EQ(slow.tick_hz, 250u);
  EXPECT_EQ(slow.moves[0].keyframes[2].tick, 875u);
  ExpectEveryKeyframeOnItsTick(slow);
  const fs::path example = fs::path(GLIDEPATH_SOURCE_DIR) / "host_sim/examples/camera_slider_keyframes.json";
  ExpectEveryKeyframeOnItsTick(ReadScenarioFile(example.string()));
}

// The speed along the path is zero at the first and last keyframes and at a hold, and nowhere
// else: checked on the reference at every tick.
TEST(Keyframes, RestsOnlyAtTheEndsAndAtHolds) {
  const Scenario scenario = ParseScenario(Slider(Frames()).dump(), "k.json");
  const Program program = PlanScenario(scenario);
  const PlannedMove& move = program.moves[0];
  const std::vector<Keyframe>& frames = scenario.moves[0].keyframes;
  for (uint32_t j = 0; j <= move.ticks; ++j) {
    const ReferenceState state = move.reference->At(static_cast<double>(j) / move.ticks);
    const double speed = std::hypot(state.velocity[0], state.velocity[1]);
    const bool rest = j == 0 || j == move.ticks || j == frames[2].tick;
    if (rest) {
      EXPECT_LT(speed, 1e-6) << "tick " << j;
    } else {
      EXPECT_GT(speed, 1e-3) << "tick " << j;
    }
  }
  // Without the hold, keyframe 2 is passed at speed.
  json through = Slider(Frames());
  through["moves"][0]["keyframes"][2]["hold"] = false;
  const Program moving = PlanScenario(ParseScenario(through.dump(), "k.json"));
  const ReferenceState at = moving.moves[0].reference->At(3.5 / 6.0);
  EXPECT_GT(std::hypot(at.velocity[0], at.velocity[1]), 10.0);
}

TEST(Keyframes, ATimingBeyondTheLimitsNamesTheKeyframeAndTheLimit) {
  json fast = Slider(Frames());
  fast["moves"][0]["keyframes"][2]["t_s"] = 2.2;  // 110 mm in 0.2 s: far beyond 250 mm/s
  try {
    PlanScenario(ParseScenario(fast.dump(), "k.json"));
    FAIL() << "planned a keyframe the slide cannot reach";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/moves/0/keyframes/2") << e.what();
    for (const char* word : {"keyframe 2", "t_s 2.2", "axis \"slide\"", "exceeds"}) {
      EXPECT_NE(e.message().find(word), std::string::npos) << word << " in: " << e.message();
    }
  }
}

struct BadKeyframes {
  const char* what;
  json scenario;
  std::string pointer;
};

TEST(Keyframes, BadKeyframesAreRefusedAtTheirPointer) {
  auto with = [](auto change) {
    json s = Slider(Frames());
    change(s["moves"][0]);
    return s;
  };
  const std::vector<BadKeyframes> cases = {
      {"not an array", with([](json& m) { m["keyframes"] = 3; }), "/moves/0/keyframes"},
      {"one keyframe", with([](json& m) { m["keyframes"] = json::array({m["keyframes"][0]}); }), "/moves/0/keyframes"},
      {"first not at 0", with([](json& m) { m["keyframes"][0]["t_s"] = 1; }), "/moves/0/keyframes/0/t_s"},
      {"times not increasing", with([](json& m) { m["keyframes"][2]["t_s"] = 2; }), "/moves/0/keyframes/2/t_s"},
      {"two on one tick", with([](json& m) { m["keyframes"][2]["t_s"] = 2.0001; }), "/moves/0/keyframes/2/t_s"},
      {"too few coordinates", with([](json& m) { m["keyframes"][1]["at"] = {150}; }), "/moves/0/keyframes/1/at"},
      {"a non-number", with([](json& m) { m["keyframes"][1]["at"][1] = "x"; }), "/moves/0/keyframes/1/at/1"},
      {"missing at", with([](json& m) { m["keyframes"][3].erase("at"); }), "/moves/0/keyframes/3"},
      {"unknown key", with([](json& m) { m["keyframes"][1]["speed"] = 2; }), "/moves/0/keyframes/1/speed"},
      {"hold not a boolean", with([](json& m) { m["keyframes"][1]["hold"] = 1; }), "/moves/0/keyframes/1/hold"},
      {"same place twice", with([](json& m) { m["keyframes"][2]["at"] = {150, 20}; }), "/moves/0/keyframes/2/at"},
      {"a profile too", with([](json& m) { m["profile"] = {{"type", "constant"}, {"duration_s", 1}}; }), "/moves/0/profile"},
      {"unknown path", with([](json& m) { m["path"] = "bezier"; }), "/moves/0/path"},
      {"path object", with([](json& m) { m["path"] = {{"type", "polyline"}}; }), "/moves/0/path"},
      {"too long for the profile", with([](json& m) {
         m["keyframes"][1]["t_s"] = 0.001;
         m["keyframes"][3]["t_s"] = 1e5;
       }), "/moves/0/keyframes/1/t_s"},
  };
  for (const BadKeyframes& c : cases) {
    try {
      ParseScenario(c.scenario.dump(), "k.json");
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), c.pointer) << c.what << ": " << e.what();
    }
  }
  json many = Slider(json::array());
  for (int k = 0; k < 66; ++k) many["moves"][0]["keyframes"].push_back({{"t_s", k}, {"at", {k, 0}}});
  EXPECT_THROW(ParseScenario(many.dump(), "k.json"), InputError);
}

}  // namespace
}  // namespace glidepath::host
