// gcode/ to scenario: programs in the style of LinuxCNC's trajectory-planner quick tests (our own)
// on a machine like its configs/XYZ.ini (8 in/s, 30 in/s^2 per axis) reach their end, are
// certified on their path and keep every axis within its limits; the machine file's rules.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/host/gcode/gcode_scenario.h"
#include "glidepath/host/gcode/machine.h"
#include "glidepath/host/planner/program.h"

namespace glidepath::host {
namespace {

namespace fs = std::filesystem;

const char* kXyz = R"({"tick_hz": 1000,
 "axes": [
   {"name": "x", "unit": "in", "counts_per_unit": 10000, "min": -10, "max": 10, "v_max": 8, "a_max": 30},
   {"name": "Y", "unit": "in", "counts_per_unit": 10000, "min": -10, "max": 10, "v_max": 8, "a_max": 30},
   {"name": "Z", "unit": "in", "counts_per_unit": 10000, "min": -10, "max": 10, "v_max": 8, "a_max": 30}],
 "gcode": {"blend": 0.001, "pause_s": 0.25}})";

std::string WriteProgram(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(GLIDEPATH_BINARY_DIR) / "gcode_scenario_test";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file.string();
}

struct QuickTest {
  const char* name;
  const char* program;
  Point end;
};

TEST(GcodeScenario, QuickTestStyleProgramsReachTheirEndOnPathWithinLimits) {
  const Machine machine = ParseMachine(kXyz, "xyz.json", std::nullopt);
  const std::vector<QuickTest> tests = {
      {"arc-arc-convex.ngc", "G20 G90 G64 P0.001\nG0 X0 Y0 Z0\nG1 X1 F120\nG3 X2 Y1 R1\nG2 X3 Y2 R1\nG1 X4\nM2\n", {4, 2, 0}},
      {"full-circles.ngc", "G20 G90\nG0 X-1 Y0\nG2 I1 F100\nG3 I1 P2\nG0 X0\nM30\n", {0, 0, 0}},
      {"helix-down.ngc", "G20 G17 G90\nG0 X1 Y0 Z0.5\nG2 X1 Y0 I-1 J0 Z-0.5 P3 F90\nG1 Z0.5 F60\nM2\n", {1, 0, 0.5}},
      {"xz-yz-arcs.ngc", "G20 G90\nG1 X1 F80\nG18 G2 X2 Z0 I0.5 K0\nG19 G3 Y1 Z0 J0.5 K0\nG17 G1 X0 Y0\nM2\n", {0, 0, 0}},
      {"splines.ngc", "G20\nG5 X1 Y1 I0.5 J0 P-0.5 Q0 F100\nG5 X2 Y0 P0 Q0.5\nG5.1 X3 Y0 I0.5 J1\nM2\n", {3, 0, 0}},
      {"metric-relative.ngc", "G21 G91 (millimetres, relative)\nG1 X25.4 Y25.4 F1500\nG2 X25.4 Y-25.4 R25.4\nG90 G20 G1 X0 Y0\nM2\n", {0, 0, 0}},
      {"dwell-photo-pause.ngc", "G20\nG0 X1\nG4 P0.5\nM240\nG0 X2\nM0\nG0 X0\nM2\n", {0, 0, 0}},
  };
  for (const QuickTest& t : tests) {
    SCOPED_TRACE(t.name);
    const GcodeScenario read = ReadGcodeScenario(WriteProgram(t.name, t.program), machine, false);
    const Program program = PlanScenario(read.scenario);
    EXPECT_LE(program.certification.max_deviation_counts, program.certification.bound_counts);
    const Point end = program.moves.back().path->End();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(end[a], t.end[a], 1e-9) << "axis " << a;
    for (const PlannedMove& move : program.moves) {
      for (int a = 0; a < 3; ++a) {
        EXPECT_LE(move.max_velocity[a], 8 * (1 + 1e-9)) << "move " << move.index;
        EXPECT_LE(move.max_acceleration[a], 30 * (1 + 1e-9)) << "move " << move.index;
      }
    }
    // Every block's move is planned, alone or inside a flowing run of optimal moves (a run has
    // no dwell inside it, so G4, M240 and M0 end one).
    std::size_t covered = 0;
    for (const PlannedMove& move : program.moves) covered += move.last_index - move.index + 1;
    EXPECT_EQ(covered, read.move_lines.size());
    if (t.name == std::string("arc-arc-convex.ngc")) {
      EXPECT_EQ(program.moves.size(), 1u) << "G64 flows through the program";
    }
    if (t.name == std::string("dwell-photo-pause.ngc")) {
      EXPECT_EQ(program.moves.size(), 3u) << "every dwell stops the flow";
    }
  }
  // The photo stop: the dwell and the trigger pulse on the move before them; M0 a dwell of pause_s.
  const GcodeScenario photo = ReadGcodeScenario(WriteProgram("photo.ngc", tests.back().program), machine, true);
  ASSERT_EQ(photo.scenario.moves.size(), 3u);
  EXPECT_DOUBLE_EQ(photo.scenario.moves[0].dwell_s, 0.55);
  EXPECT_EQ(photo.scenario.moves[0].trigger_pulse_s, 0.05);
  EXPECT_DOUBLE_EQ(photo.scenario.moves[1].dwell_s, 0.25);
  EXPECT_EQ(photo.moves_json.size(), 3u);
}

TEST(GcodeScenario, AFeedIsTheSpeedAlongThePath) {
  const Machine machine = ParseMachine(kXyz, "xyz.json", std::nullopt);
  const GcodeScenario read = ReadGcodeScenario(WriteProgram("feed.ngc", "G20 G1 X5 F120\n"), machine, false);
  const Program program = PlanScenario(read.scenario);
  EXPECT_NEAR(program.moves[0].max_velocity[0], 2.0, 1e-3);  // 120 in/min (ticks rounded up)
}

TEST(GcodeScenario, MachineFilesFollowTheGcodeRules) {
  struct Bad {
    const char* what;
    std::string text;
    const char* pointer;
  };
  auto with = [](const std::string& from, const std::string& to) {
    std::string text = kXyz;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const std::vector<Bad> cases = {
      {"a name that is no letter", with("\"name\": \"x\"", "\"name\": \"slide\""), "/axes/0/name"},
      {"two Y axes", with("\"name\": \"Z\"", "\"name\": \"y\""), "/axes/2/name"},
      {"no v_max", with(", \"v_max\": 8, \"a_max\": 30}]", ", \"a_max\": 30}]"), "/axes/2"},
      {"a unit that is not mm or in", with("\"unit\": \"in\"", "\"unit\": \"deg\""), "/axes/0/unit"},
      {"mixed units", with("\"unit\": \"in\"", "\"unit\": \"mm\""), "/axes/1/unit"},
      {"moves", with("\"tick_hz\": 1000", "\"tick_hz\": 1000, \"moves\": []"), "/moves"},
      {"unknown gcode key", with("\"pause_s\"", "\"pause\""), "/gcode/pause"},
      {"negative blend", with("\"blend\": 0.001", "\"blend\": -1"), "/gcode/blend"},
      {"start of the wrong width", with("\"pause_s\": 0.25", "\"start\": [0, 0]"), "/gcode/start"},
      {"start outside min/max", with("\"pause_s\": 0.25", "\"start\": [0, 0, 11]"), "/gcode/start/2"},
  };
  for (const Bad& c : cases) {
    try {
      ParseMachine(c.text, "m.json", std::nullopt);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), c.pointer) << c.what << ": " << e.what();
    }
  }
  EXPECT_TRUE(IsGcodeFile("a/b.NGC"));
  EXPECT_TRUE(IsGcodeFile("part.tap"));
  EXPECT_FALSE(IsGcodeFile("scenario.json"));
  EXPECT_FALSE(IsGcodeFile("dir.g/scenario"));
}

TEST(GcodeScenario, ProgramErrorsNameTheLine) {
  const Machine machine = ParseMachine(kXyz, "xyz.json", std::nullopt);
  try {
    ReadGcodeScenario(WriteProgram("limits.ngc", "G20\nG0 X1\nG1 X12 F10\n"), machine, false);
    FAIL() << "a path beyond max was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("limits.ngc:3:1: the path leaves axis X's range"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadGcodeScenario(WriteProgram("still.ngc", "G20 (nothing)\nM2\n"), machine, false), InputError);
}

}  // namespace
}  // namespace glidepath::host
