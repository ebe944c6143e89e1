// gcode/ reader: every supported word's effect on the toolpath, the notes for ignored words, the
// errors at FILE:LINE:COLUMN, and a million blocks streamed with memory that does not grow.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/host/gcode/arc_pieces.h"
#include "glidepath/host/gcode/toolpath.h"
#include "glidepath/host/geometry/builders.h"

namespace glidepath::host {
namespace {

constexpr double kPi = 3.14159265358979323846;

GcodeMachine Xyz(bool inches = false) {
  GcodeMachine m;
  m.axis_count = 3;
  m.axis_of_letter = {{0, 1, 2, -1, -1, -1}};
  m.counts_per_unit = {1000, 1000, 1000};
  m.inches = inches;
  m.blend = 0.05;
  m.pause_s = 1.5;
  m.min = {std::nullopt, std::nullopt, std::nullopt};
  m.max = {std::nullopt, std::nullopt, std::optional<double>(100)};
  return m;
}

struct Read {
  std::vector<ToolpathMove> moves;
  std::vector<std::string> notes;
};

Read ReadProgram(const std::string& text, const GcodeMachine& machine = Xyz()) {
  std::istringstream in(text);
  GcodeReader reader(in, "p.ngc", machine);
  Read out;
  while (auto move = reader.Next()) out.moves.push_back(*move);
  out.notes = reader.notes();
  return out;
}

Point End(const ToolpathMove& move) { return PiecePosition(move.pieces.back(), 3, 1.0); }

double Length(const ToolpathMove& move) {
  double length = 0;
  for (const CubicPiece& piece : move.pieces) {
    Point last = PiecePosition(piece, 3, 0);
    for (int j = 1; j <= 2000; ++j) {
      const Point p = PiecePosition(piece, 3, j / 2000.0);
      length += Distance(p, last, 3);
      last = p;
    }
  }
  return length;
}

TEST(GcodeReader, LinesUnitsDistanceModesFeedAndPathControl) {
  const Read r = ReadProgram(
      "G21 G90 G64 P0.01\n"
      "G0 X10 Y5\n"
      "G1 X20 F600\n"
      "G91 Y10\n"
      "G20 G1 X1 F60\n"  // one inch, at 60 inches a minute
      "G61 G90 G21 Z-2\n"
      "G64 X0\n"
      "G61.1 X1 Y1 Z1\n");
  ASSERT_EQ(r.moves.size(), 7u);
  EXPECT_EQ(r.moves[0].kind, ToolpathKind::kRapid);
  EXPECT_EQ(End(r.moves[0])[0], 10);
  EXPECT_EQ(End(r.moves[0])[1], 5);
  EXPECT_EQ(r.moves[0].blend, 0.01);
  EXPECT_EQ(r.moves[1].kind, ToolpathKind::kFeed);
  EXPECT_DOUBLE_EQ(r.moves[1].feed, 10.0);  // 600 mm/min
  EXPECT_EQ(End(r.moves[2])[1], 15);         // G91: relative
  EXPECT_DOUBLE_EQ(End(r.moves[3])[0], 45.4);
  EXPECT_DOUBLE_EQ(r.moves[3].feed, 25.4);
  EXPECT_EQ(End(r.moves[4])[2], -2);
  EXPECT_FALSE(r.moves[4].blend.has_value());  // G61: exact stop
  EXPECT_EQ(r.moves[5].blend, 0.05);             // G64 without P: the machine's
  EXPECT_FALSE(r.moves[6].blend.has_value());  // G61.1
  // An inch machine reading a millimetre program.
  const Read inch = ReadProgram("G21 G1 X25.4 F254\n", Xyz(true));
  EXPECT_DOUBLE_EQ(End(inch.moves[0])[0], 1.0);
  EXPECT_DOUBLE_EQ(inch.moves[0].feed, 10.0 / 60);
}

TEST(GcodeReader, ArcsByCentreByRadiusFullTurnsHelicesAndPlanes) {
  // A quarter circle of radius 10 about (10, 0), clockwise by its centre, then again by R.
  Read r = ReadProgram("G1 F100\nG2 X10 Y10 I10 J0\nG2 X20 Y0 R10\n");
  ASSERT_EQ(r.moves.size(), 2u);
  EXPECT_NEAR(End(r.moves[0])[0], 10, 1e-12);
  EXPECT_NEAR(Length(r.moves[0]), kPi * 5, 1e-4);
  const Point mid = PiecePosition(r.moves[0].pieces[0], 3, 0.5);
  EXPECT_NEAR(std::hypot(mid[0] - 10, mid[1]), 10, 1e-6);
  EXPECT_LT(mid[0], 10);  // clockwise from (0, 0) about (10, 0): up the left side
  const Point mid2 = PiecePosition(r.moves[1].pieces[0], 3, 0.5);
  EXPECT_NEAR(std::hypot(mid2[0] - 10, mid2[1]), 10, 1e-6);  // R 10: the same centre
  // R negative: the long way round (three quarters).
  r = ReadProgram("G1 F100\nG2 X10 Y10 R-10\n");
  EXPECT_NEAR(Length(r.moves[0]), 1.5 * kPi * 10, 1e-3);
  // A full circle, then two turns of a helix rising 4, then absolute centres (G90.1).
  r = ReadProgram("G1 F100\nG2 I5\nG3 I5 Z4 P2\nG90.1 G2 X10 I5 J0\n");
  ASSERT_EQ(r.moves.size(), 3u);
  EXPECT_NEAR(Length(r.moves[0]), 2 * kPi * 5, 1e-3);
  EXPECT_NEAR(Length(r.moves[1]), std::hypot(4 * kPi * 5, 4), 1e-3);
  EXPECT_NEAR(End(r.moves[1])[2], 4, 1e-12);
  EXPECT_NEAR(Length(r.moves[2]), kPi * 5, 1e-3);
  // G18 (XZ, offsets I K) and G19 (YZ, offsets J K).
  r = ReadProgram("G1 F100\nG18 G2 X10 Z0 I5 K0\nG19 G3 Y10 Z0 J5 K0\n");
  ASSERT_EQ(r.moves.size(), 2u);
  EXPECT_NEAR(Length(r.moves[0]), kPi * 5, 1e-3);
  EXPECT_NEAR(Length(r.moves[1]), kPi * 5, 1e-3);
  EXPECT_EQ(PiecePosition(r.moves[0].pieces[0], 3, 0.5)[1], 0);  // Y stays
  // Every arc within the stated fraction of a count of its circle.
  r = ReadProgram("G1 F100\nG2 X30 Y0 I15 J0\n");
  for (const CubicPiece& piece : r.moves[0].pieces) {
    for (int j = 0; j <= 200; ++j) {
      const Point p = PiecePosition(piece, 3, j / 200.0);
      EXPECT_LE(std::fabs(std::hypot(p[0] - 15, p[1]) - 15) * 1000, kArcToleranceCounts);
    }
  }
}

TEST(GcodeReader, CubicAndQuadraticSplines) {
  const Read r = ReadProgram("G1 F100\nG5 X10 Y0 I2 J3 P-2 Q3\nG5 X20 Y0 P-2 Q-3\nG5.1 X30 Y0 I5 J6\n");
  ASSERT_EQ(r.moves.size(), 3u);
  const std::vector<Point> first = ControlPoints(r.moves[0].pieces[0], 3);
  EXPECT_NEAR(first[1][0], 2, 1e-12);
  EXPECT_NEAR(first[1][1], 3, 1e-12);
  EXPECT_NEAR(first[2][0], 8, 1e-12);
  EXPECT_NEAR(first[2][1], 3, 1e-12);
  // No I J: the start direction continues the last (I J = -P -Q of the G5 before).
  const std::vector<Point> second = ControlPoints(r.moves[1].pieces[0], 3);
  EXPECT_NEAR(second[1][0], 12, 1e-12);
  EXPECT_NEAR(second[1][1], -3, 1e-12);
  // The quadratic through its control point (25, 6): at u = 1/2 it is at (27.5... ) the average.
  const Point mid = PiecePosition(r.moves[2].pieces[0], 3, 0.5);
  EXPECT_NEAR(mid[0], 0.25 * 20 + 0.5 * 25 + 0.25 * 30, 1e-12);
  EXPECT_NEAR(mid[1], 0.5 * 6, 1e-12);
}

TEST(GcodeReader, DwellsPausesTriggersAndTheEnd) {
  const Read r = ReadProgram("G1 X1 F60\nG4 P0.5\nM0\nM240\nM1\nM30\nthis is not G-code\n");
  ASSERT_EQ(r.moves.size(), 5u);
  EXPECT_EQ(r.moves[1].kind, ToolpathKind::kDwell);
  EXPECT_EQ(r.moves[1].dwell_s, 0.5);
  EXPECT_EQ(r.moves[2].kind, ToolpathKind::kPause);
  EXPECT_EQ(r.moves[2].dwell_s, 1.5);
  EXPECT_EQ(r.moves[3].kind, ToolpathKind::kTrigger);
  EXPECT_EQ(r.moves[4].kind, ToolpathKind::kPause);
  EXPECT_EQ(r.moves[4].line, 5);
  EXPECT_EQ(ReadProgram("G1 X1 F60\nM2\nG1 X2\n").moves.size(), 1u);
}

TEST(GcodeReader, IgnoredWordsGetOneNoteEach) {
  const Read r = ReadProgram(
      "%\n(header)\nN10 G17 G21 G40 G49 G54 G80 G94 T1 M6 ; tool\nS1000 M3\nM8\nG1 X1 F100 M4 S2000\n"
      "M5 M9 (again)\n%\n");
  EXPECT_EQ(r.moves.size(), 1u);
  for (const char* word : {"%", "( )", ";", "block numbers", "G40", "G49", "G54", "G80", "T ", "M6", "spindle speeds", "M3", "M7"}) {
    int count = 0;
    for (const std::string& note : r.notes) count += note.find(word) != std::string::npos;
    EXPECT_EQ(count, 1) << word;
  }
}

struct BadProgram {
  const char* text;
  int line;
  int column;
  const char* says;
};

TEST(GcodeReader, BadProgramsAreRefusedAtTheirLineAndColumn) {
  const std::vector<BadProgram> cases = {
      {"X1\n", 1, 1, "without a motion mode"},
      {"G1 X1\n", 1, 1, "no feed rate"},
      {"G1 F10\nG0 G1 X1\n", 2, 4, "one modal group"},
      {"G1 F10 X1 X2\n", 1, 11, "twice"},
      {"G1 F10 A1\n", 1, 8, "no A axis"},
      {"G1 F10 E1\n", 1, 8, "unknown word E"},
      {"G43 H1\n", 1, 1, "unsupported G code G43"},
      {"M98\n", 1, 1, "unsupported M code"},
      {"G93 G1 X1\n", 1, 1, "only G94"},
      {"G1 F10 X1 I2\n", 1, 11, "nothing to use it"},
      {"G4\n", 1, 1, "needs P"},
      {"G4 P1 X2\n", 1, 1, "no axis words"},
      {"G1 F10\nG2 X10\n", 2, 1, "centre offsets"},
      {"G1 F10\nG2 X10 I5 K1\n", 2, 11, "not a centre offset"},
      {"G1 F10\nG2 X10 I4\n", 2, 1, "not on one circle"},
      {"G1 F10\nG2 X10 R2\n", 2, 8, "too small"},
      {"G1 F10\nG2 I5 P1.5\n", 2, 7, "whole number"},
      {"G1 F10\nG2 X0 Y0 R5\n", 2, 10, "full circle"},
      {"G1 F10\nG18 G5 X1 I1 J1 P1 Q1\n", 2, 5, "XY plane"},
      {"G1 F10\nG5 X1 P1 Q1\n", 2, 1, "first G5"},
      {"G1 F10\nG5.1 X1 I1\n", 2, 1, "both I and J"},
      {"G1 F10 Z101\n", 1, 1, "beyond max 100"},
      {"G1 F10\nG2 X0 Y0 I0 J60 Z0 (rises past)\nG1 Z120\n", 3, 1, "beyond max"},
      {"G1 F10 X[1/0]\n", 1, 11, "division by zero"},
  };
  for (const BadProgram& c : cases) {
    try {
      ReadProgram(c.text);
      ADD_FAILURE() << c.text << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "p.ngc:" + std::to_string(c.line) + ":" + std::to_string(c.column)) << c.text << ": " << e.what();
      EXPECT_NE(e.message().find(c.says), std::string::npos) << c.text << ": " << e.what();
    }
  }
}

// A program generated as it is read: a million blocks, never in memory at once.
class GeneratedProgram : public std::streambuf {
 public:
  explicit GeneratedProgram(int blocks) : blocks_(blocks) {}

 protected:
  int_type underflow() override {
    if (next_ >= blocks_) return traits_type::eof();
    line_ = "G1 X" + std::to_string(next_ % 100 + 1) + " Y" + std::to_string(next_ % 7) + " F3000\n";
    ++next_;
    setg(line_.data(), line_.data(), line_.data() + line_.size());
    return traits_type::to_int_type(line_[0]);
  }

 private:
  int blocks_;
  int next_ = 0;
  std::string line_;
};

long MaxResidentKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

TEST(GcodeReader, AMillionBlocksStreamInMemoryThatDoesNotGrow) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan keeps freed blocks resident in its quarantine (256 MB by default), so peak RSS grows
  // whatever the reader holds; the release and aarch64 builds check the bound.
  GTEST_SKIP() << "peak RSS means nothing under AddressSanitizer";
#endif
  GeneratedProgram source(1000000);
  std::istream in(&source);
  GcodeReader reader(in, "big.ngc", Xyz());
  const long before = MaxResidentKb();
  long moves = 0;
  while (auto move = reader.Next()) ++moves;
  EXPECT_EQ(moves, 1000000);
  EXPECT_EQ(reader.line(), 1000000);
  EXPECT_LT(MaxResidentKb() - before, 4096) << "kB of growth";
}

}  // namespace
}  // namespace glidepath::host
