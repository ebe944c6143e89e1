// scenario/: the strict reader (keys, types, domains, pointers) and the timing rule.
#include <gtest/gtest.h>

#include <string>

#include "glidepath/host/scenario/json_input.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/scenario/timing.h"
#include "glidepath/common/input_error.h"

namespace glidepath::host {
namespace {

using nlohmann::json;

json MinimalScenario() {
  return json::parse(R"({
    "tick_hz": 1000,
    "axes": [{"name": "x", "unit": "mm", "counts_per_unit": 80, "min": 0, "max": 100, "v_max": 50, "a_max": 500},
             {"name": "y", "counts_per_unit": 10}],
    "moves": [{"path": {"type": "polyline", "points": [[0, 0], [10, 5]]},
               "profile": {"type": "constant", "duration_s": 1, "fit": true},
               "dwell_s": 0.5, "trigger_pulse_s": 0.01},
              {"path": {"type": "polyline", "points": [[10, 5], [0, 0]]},
               "profile": {"type": "constant", "duration_s": 2}}],
    "faults": [], "sim": {}
  })");
}

// The pointer of the InputError that parsing `scenario` throws ("<none>" when it parses).
std::string ErrorPointer(const json& scenario) {
  try {
    ParseScenario(scenario.dump(), "s.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "s.json");
    EXPECT_FALSE(e.message().empty());
    return e.pointer();
  }
  return "<none>";
}

TEST(Scenario, ReadsEveryField) {
  const Scenario s = ParseScenario(MinimalScenario().dump(), "s.json");
  EXPECT_EQ(s.tick_hz, 1000u);
  EXPECT_DOUBLE_EQ(s.tolerance_counts, 0.25);
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].name, "x");
  EXPECT_EQ(s.axes[0].unit, "mm");
  EXPECT_DOUBLE_EQ(*s.axes[0].a_max, 500);
  EXPECT_FALSE(s.axes[1].min.has_value());
  EXPECT_EQ(s.axes[1].unit, "unit");
  ASSERT_EQ(s.moves.size(), 2u);
  EXPECT_TRUE(s.moves[0].profile.fit);
  EXPECT_EQ(s.moves[0].path->piece_count(), 1u);
  EXPECT_DOUBLE_EQ(s.moves[1].profile.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(s.moves[0].dwell_s, 0.5);
  EXPECT_DOUBLE_EQ(*s.moves[0].trigger_pulse_s, 0.01);
  EXPECT_EQ(s.moves[1].pointer, "/moves/1");
  EXPECT_TRUE(s.faults.has_value());
  EXPECT_TRUE(s.sim.has_value());
}

TEST(Scenario, NamesTheOffendingValue) {
  struct Case {
    const char* pointer;      // where to change the minimal scenario
    json value;               // the new value (null: remove the key)
    const char* expected;     // the pointer in the error
  };
  const Case cases[] = {
      {"/tick_hz", nullptr, ""},
      {"/tick_hz", 0, "/tick_hz"},
      {"/tick_hz", 999.5, "/tick_hz"},
      {"/tick_hz", "fast", "/tick_hz"},
      {"/tolerance_counts", -1, "/tolerance_counts"},
      {"/tolerance_counts", 1e-320, "/tolerance_counts"},  // was refused at /moves/0/path
      {"/colour", "red", "/colour"},
      {"/axes", json::array(), "/axes"},
      {"/axes/1/name", "x", "/axes/1/name"},
      {"/axes/1/name", "a b", "/axes/1/name"},
      {"/axes/0/counts_per_unit", 0, "/axes/0/counts_per_unit"},
      {"/axes/0/max", -5, "/axes/0/max"},
      {"/axes/0/v_max", -5, "/axes/0/v_max"},
      {"/axes/0/gain", 3, "/axes/0/gain"},
      {"/moves", json::array(), "/moves"},
      {"/moves/1/speed", 3, "/moves/1/speed"},
      {"/moves/1/dwell_s", -1, "/moves/1/dwell_s"},
      {"/moves/0/trigger_pulse_s", -0.1, "/moves/0/trigger_pulse_s"},
      {"/moves/0/path", 3, "/moves/0/path"},
      {"/moves/1/path/points/0", json::array({10, 6}), "/moves/1/path"},
      {"/moves/1/path/points/1", json::array({0}), "/moves/1/path/points/1"},
      {"/moves/1/profile/duration_s", -2, "/moves/1/profile/duration_s"},
      {"/faults", json::object(), "/faults"},
      {"/sim", json::array(), "/sim"},
  };
  for (const Case& c : cases) {
    json scenario = MinimalScenario();
    const json::json_pointer where(c.pointer);
    if (c.value.is_null()) {
      scenario[where.parent_pointer()].erase(where.back());
    } else {
      scenario[where] = c.value;
    }
    EXPECT_EQ(ErrorPointer(scenario), c.expected) << c.pointer;
  }
}

TEST(Scenario, RefusesDuplicateKeysAndBadSyntax) {
  try {
    ParseJsonText(R"({"a": [1, {"b": 1, "c": 2, "b": 3}]})", "f.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/a/1/b");
  }
  try {
    ParseJsonText("{\n  \"a\": [1, 2,]\n}", "f.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/a");  // the array being read when the text went wrong
    EXPECT_NE(e.message().find("line 2"), std::string::npos) << e.message();
  }
  EXPECT_THROW(ReadScenarioFile("/nonexistent/s.json"), InputError);
}

TEST(Scenario, PointersEscapeKeys) {
  EXPECT_EQ(JsonPointerAppend("/a", "b/c~d"), "/a/b~1c~0d");
  EXPECT_EQ(JsonPointerAppend("/a", std::size_t{3}), "/a/3");
}

TEST(Timing, FollowsTheRule) {
  EXPECT_EQ(MoveTicks(8.0, 1000, DurationKind::kGiven, "f", "/p"), 8000u);
  EXPECT_EQ(MoveTicks(0.0004, 1000, DurationKind::kGiven, "f", "/p"), 1u);  // never 0
  EXPECT_EQ(MoveTicks(1.0015, 1000, DurationKind::kGiven, "f", "/p"), 1002u);
  EXPECT_EQ(MoveTicks(1.0001, 1000, DurationKind::kComputed, "f", "/p"), 1001u);
  EXPECT_EQ(MoveTicks(2.0, 100, DurationKind::kComputed, "f", "/p"), 200u);
  EXPECT_EQ(DwellTicks(0.0, 1000, "f", "/p"), 0u);
  EXPECT_EQ(DwellTicks(1.25, 20000, "f", "/p"), 25000u);
  EXPECT_EQ(PulseTicks(0.0001, 1000, "f", "/p"), 1u);
  EXPECT_EQ(PulseTicks(0.0, 1000, "f", "/p"), 0u);
  EXPECT_THROW(MoveTicks(1e9, 20000, DurationKind::kGiven, "f", "/p"), InputError);
  EXPECT_THROW(MoveTicks(0.0, 1000, DurationKind::kGiven, "f", "/p"), InputError);
}

}  // namespace
}  // namespace glidepath::host
