// gcode/ to scenario: programs in the style of LinuxCNC's trajectory-planner quick tests (our own)
// on a machine like its configs/XYZ.ini (8 in/s, 30 in/s^2 per axis) reach their end, are
// certified on their path and keep every axis within its limits; the machine file's rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/host/gcode/gcode_scenario.h"
#include "glidepath/host/gcode/machine.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/reference/reference_move.h"
#include "test_files.h"

namespace glidepath::host {
namespace {

const char* kXyz = R"({"tick_hz": 1000,
 "axes": [
   {"name": "x", "unit": "in", "counts_per_unit": 10000, "min": -10, "max": 10, "v_max": 8, "a_max": 30},
   {"name": "Y", "unit": "in", "counts_per_unit": 10000, "min": -10, "max": 10, "v_max": 8, "a_max": 30},
   {"name": "Z", "unit": "in", "counts_per_unit": 10000, "min": -10, "max": 10, "v_max": 8, "a_max": 30}],
 "gcode": {"blend": 0.001, "pause_s": 0.25}})";

std::string WriteProgram(const std::string& name, const std::string& text) {
  return WriteTestFile("gcode_scenario_test", name, text);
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
    EXPECT_EQ(covered, read.scenario.move_sources.size());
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

// Programs of the kinds LinuxCNC's quick tests exercise (our own): a chain of arcs that meet at
// corners (a sawtooth), tangent arcs into lines, an arc of 0.01 in chords, a 16-gon under
// the machine's default blend, a helix entered and left by lines, arcs in G18 and G19 blended
// with lines, a square spiral under G64 P. Each reaches its programmed end; at every tick the
// reference is within the program's largest blend tolerance (and the certified count bound) of
// the programmed path; every axis keeps its velocity and acceleration limits at every tick.
std::string SawtoothArcs() {
  std::string text = "G20 G90 G64 P0.002\nG0 X0 Y0 Z0\nF600\n";
  for (int k = 0; k < 12; ++k) {
    text += std::string(k % 2 ? "G3" : "G2") + " X" + std::to_string(0.25 * (k + 1)) + " Y" + (k % 2 ? "-0.1" : "0.1") +
            " R0.3\n";
  }
  return text + "M2\n";
}

// A CAM-style arc of chords: 100 segments of 0.01 in around a circle of radius 0.5 in.
std::string ShortSegments() {
  std::string text = "G20 G90 G64 P0.0005\nG0 X0.5 Y0\nF480\n";
  for (int k = 1; k <= 100; ++k) {
    const double angle = 0.02 * k;
    text += "G1 X" + std::to_string(0.5 * std::cos(angle)) + " Y" + std::to_string(0.5 * std::sin(angle)) + "\n";
  }
  return text + "M2\n";
}

std::string SixteenGon() {
  std::string text = "G20 G90 G61\nG0 X0.3 Y0\nG64\n";
  for (int k = 1; k <= 16; ++k) {
    const double angle = 2 * M_PI * k / 16;
    text += "G1 X" + std::to_string(0.3 * std::cos(angle)) + " Y" + std::to_string(0.3 * std::sin(angle)) + " F300\n";
  }
  return text + "M2\n";
}

std::string SquareSpiral() {
  std::string text = "G20 G90 G64 P0.005\nG0 X0 Y0\nF900\n";
  double x = 0, y = 0;
  for (int k = 1; k <= 14; ++k) {
    const double step = 0.1 * k;
    (k % 2 ? x : y) += (k % 4 == 1 || k % 4 == 2) ? step : -step;
    text += "G1 X" + std::to_string(x) + " Y" + std::to_string(y) + "\n";
  }
  return text + "M2\n";
}

// The distance from `at` to the programmed path near where the motion has got to (`*piece`,
// advanced as the motion goes): each piece sampled in 256 chords.
double DistanceToProgram(const std::vector<CubicPiece>& program, int axes, const Point& at, std::size_t* piece) {
  double best = INFINITY;
  std::size_t best_piece = *piece;
  const std::size_t first = *piece >= 2 ? *piece - 2 : 0;
  for (std::size_t p = first; p < std::min(program.size(), *piece + 24); ++p) {
    Point previous = PiecePosition(program[p], axes, 0.0);
    for (int k = 1; k <= 256; ++k) {
      const Point next = PiecePosition(program[p], axes, k / 256.0);
      double along = 0, norm2 = 0;
      for (int i = 0; i < axes; ++i) {
        along += (at[i] - previous[i]) * (next[i] - previous[i]);
        norm2 += (next[i] - previous[i]) * (next[i] - previous[i]);
      }
      const double f = norm2 > 0 ? std::clamp(along / norm2, 0.0, 1.0) : 0.0;
      Point foot{};
      for (int i = 0; i < axes; ++i) foot[i] = previous[i] + f * (next[i] - previous[i]);
      const double d = Distance(at, foot, axes);
      if (d < best) {
        best = d;
        best_piece = p;
      }
      previous = next;
    }
  }
  *piece = best_piece;
  return best;
}

TEST(GcodeScenario, LinuxCncQuickTestKindsStayOnTheirPathWithinTheBlendTolerance) {
  const Machine machine = ParseMachine(kXyz, "xyz.json", std::nullopt);
  const std::vector<QuickTest> tests = {
      {"arc-sawtooth.ngc", nullptr, {3, -0.1, 0}},
      {"tangent-arcs-lines.ngc", "G20 G90 G64 P0.001\nG0 X0 Y0\nG1 X0.5 F480\nG2 X1 Y-0.5 I0 J-0.5\nG3 X1.5 Y-1 I0.5 J0\nG1 X2.5\nG1 Y0\nM2\n", {2.5, 0, 0}},
      {"short-segments.ngc", nullptr, {std::stod(std::to_string(0.5 * std::cos(2.0))), std::stod(std::to_string(0.5 * std::sin(2.0))), 0}},
      {"sixteen-gon.ngc", nullptr, {0.3, 0, 0}},
      {"helix-in-and-out.ngc", "G20 G17 G90 G64 P0.001\nG0 X0 Y0 Z-0.2\nG1 X1 Z0 F300\nG2 X1 Y0 Z0.8 I0 J-0.5 P2\nG1 Y0.5\nG1 Z0\nM2\n", {1, 0.5, 0}},
      {"g18-g19-blends.ngc", "G20 G90 G64 P0.002\nG0 X0 Y0 Z0\nG1 X0.5 F360\nG18 G2 X1 Z0 I0.25 K0\nG1 Y0.5\nG19 G3 Y1 Z0 J0.25 K0\nG17 G1 X0 Y0\nM2\n", {0, 0, 0}},
      {"square-spiral.ngc", nullptr, {0, 0, 0}},
  };
  for (QuickTest t : tests) {
    SCOPED_TRACE(t.name);
    std::string text = t.program ? t.program : "";
    if (t.name == std::string("arc-sawtooth.ngc")) text = SawtoothArcs();
    if (t.name == std::string("short-segments.ngc")) text = ShortSegments();
    if (t.name == std::string("sixteen-gon.ngc")) text = SixteenGon();
    if (t.name == std::string("square-spiral.ngc")) {
      text = SquareSpiral();
      double x = 0, y = 0;
      for (int k = 1; k <= 14; ++k) (k % 2 ? x : y) += (k % 4 == 1 || k % 4 == 2) ? 0.1 * k : -0.1 * k;
      t.end = {x, y, 0};
    }
    const GcodeScenario read = ReadGcodeScenario(WriteProgram(t.name, text), machine, false);
    const Program program = PlanScenario(read.scenario);
    EXPECT_LE(program.certification.max_deviation_counts, program.certification.bound_counts);
    std::vector<CubicPiece> programmed;
    double blend = 0;
    for (const MoveSpec& move : read.scenario.moves) {
      for (const CubicPiece& p : move.path->pieces()) programmed.push_back(p);
      blend = std::max(blend, move.blend.value_or(0.0));
    }
    EXPECT_GT(blend, 0);
    const double slack = program.certification.bound_counts / 10000 + 1e-6;
    double farthest = 0;
    std::size_t piece = 0;
    Point last{};
    for (const PlannedMove& move : program.moves) {
      ReferenceCursor cursor(*move.reference);
      for (uint32_t j = 0; j <= move.ticks; ++j) {
        const ReferenceState state = cursor.Advance(static_cast<double>(j) / move.ticks);
        last = state.position;
        farthest = std::max(farthest, DistanceToProgram(programmed, 3, state.position, &piece));
      }
      for (int a = 0; a < 3; ++a) {
        EXPECT_LE(move.max_velocity[a], 8 * (1 + 1e-9)) << "move " << move.index;
        EXPECT_LE(move.max_acceleration[a], 30 * (1 + 1e-9)) << "move " << move.index;
      }
    }
    EXPECT_LE(farthest, blend + slack);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(last[a], t.end[a], 1e-6) << "axis " << a;
    std::printf("%-24s %3zu blocks, %2zu planned moves, %.3f s, farthest from the program %.5f in (blend %.4f)\n", t.name,
                read.scenario.moves.size(), program.moves.size(), program.duration_s(), farthest, blend);
  }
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

// The planner's errors at a G-code program's move name the block that made it, not /moves/N.
TEST(GcodeScenario, PlannerErrorsNameTheBlockThatMadeTheMove) {
  const Machine machine = ParseMachine(kXyz, "xyz.json", std::nullopt);
  const std::string file = WriteProgram("long-dwell.ngc", "G20 G90\nG0 X0 Y0\nG1 X1 F300\n  G2 X2 Y-1 I0 J-1\nG4 P10000000\nG1 X3\nM2\n");
  const GcodeScenario read = ReadGcodeScenario(file, machine, false);
  ASSERT_EQ(read.scenario.move_sources.size(), 3u);  // G0 to where the machine stands moves nothing
  EXPECT_EQ(read.scenario.move_sources[1].line, 4);
  EXPECT_EQ(read.scenario.move_sources[1].column, 3);
  try {
    PlanScenario(read.scenario);
    FAIL() << "a dwell of 10^7 s was planned";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/moves/1/dwell_s");
    const InputError located = AtMoveSource(read.scenario, e);
    EXPECT_EQ(std::string(located.what()), file + ":4:3: dwell_s: " + e.message());
    EXPECT_EQ(located.pointer(), "");
  }
  // A scenario file's errors keep their pointer.
  Scenario plain = read.scenario;
  plain.move_sources.clear();
  const InputError at_json(plain.file, "/moves/1/dwell_s", "too long");
  EXPECT_EQ(std::string(AtMoveSource(plain, at_json).what()), std::string(at_json.what()));
  // Pointers elsewhere, or past the moves, are left alone too.
  const InputError at_axes(read.scenario.file, "/axes/0", "no");
  EXPECT_EQ(AtMoveSource(read.scenario, at_axes).pointer(), "/axes/0");
  const InputError past(read.scenario.file, "/moves/3", "no");
  EXPECT_EQ(AtMoveSource(read.scenario, past).pointer(), "/moves/3");
}

// j_max in the machine file reaches the scenario's axes, and a curved program keeps it per tick.
TEST(GcodeScenario, MachineJerkLimitsBindOnCurvedPrograms) {
  std::string text = kXyz;
  for (std::size_t at = text.find("\"a_max\": 30"); at != std::string::npos; at = text.find("\"a_max\": 30", at + 1)) {
    text.insert(at + 11, ", \"j_max\": 1000");
  }
  const Machine machine = ParseMachine(text, "xyz.json", std::nullopt);
  for (const AxisSpec& axis : machine.scenario.axes) EXPECT_EQ(axis.j_max, 1000);
  const GcodeScenario read =
      ReadGcodeScenario(WriteProgram("jerk.ngc", "G20 G90 G64 P0.001\nG0 X0 Y0\nG1 X1 F300\nG2 X2 Y-1 I0 J-1\nG1 Y0\nM2\n"), machine, false);
  const Program program = PlanScenario(read.scenario);
  double most = 0;
  for (const PlannedMove& move : program.moves) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(move.max_jerk[a], 1000 * 1.001) << "move " << move.index << " axis " << a;
      most = std::max(most, move.max_jerk[a]);
    }
  }
  EXPECT_GT(most, 500);  // the limit binds
}

}  // namespace
}  // namespace glidepath::host
