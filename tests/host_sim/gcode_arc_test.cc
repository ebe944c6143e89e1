// gcode/ arcs: every G2/G3 shape (quarter, small, full, several turns, both directions, helical,
// spiral, every plane) as cubic pieces within kArcToleranceCounts of the true arc, sampled densely.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "glidepath/host/gcode/arc_pieces.h"

namespace glidepath::host {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct ArcCase {
  const char* what;
  ArcSpec arc;
  double counts_per_unit;
};

ArcSpec Arc(int first, int second, double radius, double start_angle, double sweep, double rise,
            double radius_drift = 0) {
  ArcSpec arc;
  arc.axes = 4;
  arc.first = first;
  arc.second = second;
  arc.center_first = 3;
  arc.center_second = -2;
  const double end_angle = start_angle + sweep, end_radius = radius + radius_drift;
  arc.start[first] = 3 + radius * std::cos(start_angle);
  arc.start[second] = -2 + radius * std::sin(start_angle);
  arc.end[first] = 3 + end_radius * std::cos(end_angle);
  arc.end[second] = -2 + end_radius * std::sin(end_angle);
  for (int a = 0; a < 4; ++a) {
    if (a == first || a == second) continue;
    arc.start[a] = 1.5 * a;
    arc.end[a] = 1.5 * a + rise * (a + 1);
  }
  arc.sweep = sweep;
  return arc;
}

TEST(GcodeArc, PiecesStayWithinTheStatedFractionOfACount) {
  const std::vector<ArcCase> cases = {
      {"quarter, ccw", Arc(0, 1, 10, 0.3, kPi / 2, 0), 1000},
      {"small", Arc(0, 1, 50, 1.0, 0.01, 0), 1000},
      {"large radius, cw", Arc(0, 1, 2000, -0.4, -2.5, 0), 1000},
      {"full circle", Arc(0, 1, 25, 0.7, 2 * kPi, 0), 400},
      {"three turns, helical", Arc(0, 1, 8, 0.1, -6 * kPi, 30), 1000},
      {"steep helix", Arc(0, 1, 2, 0, 2 * kPi, 200), 1000},
      {"spiral (radii differ by 2 um)", Arc(0, 1, 10, 0.2, 3.0, 0, 0.002), 1000},
      {"XZ plane (G18)", Arc(2, 0, 12, 2.0, -1.7, 4), 2540},
      {"YZ plane (G19)", Arc(1, 2, 0.5, -1.0, 4.0, -3), 10000},
  };
  for (const ArcCase& c : cases) {
    const double max_error = kArcToleranceCounts / c.counts_per_unit;
    const std::vector<CubicPiece> pieces = ArcPieces(c.arc, max_error, 100000);
    const Path path(c.arc.axes, pieces);  // the pieces meet
    for (int a = 0; a < c.arc.axes; ++a) {
      EXPECT_EQ(path.Start()[a], c.arc.start[a]) << c.what;
      EXPECT_NEAR(path.End()[a], c.arc.end[a], 1e-12 * (1 + std::fabs(c.arc.end[a]))) << c.what;
    }
    double worst = 0;
    const double n = static_cast<double>(pieces.size());
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      for (int j = 0; j <= 1000; ++j) {
        const double u = j / 1000.0;
        worst = std::max(worst, ArcDeviation(c.arc, PiecePosition(pieces[i], c.arc.axes, u), (i + u) / n));
      }
    }
    EXPECT_LE(worst * c.counts_per_unit, kArcToleranceCounts) << c.what << ": " << pieces.size() << " pieces";
    // And not absurdly many: a quarter turn never needs more than the bound asks.
    EXPECT_LE(pieces.size(), 4 * static_cast<std::size_t>(std::ceil(std::fabs(c.arc.sweep) / 0.05) + 1)) << c.what;
  }
}

TEST(GcodeArc, DegenerateArcsAreRefused) {
  ArcSpec zero_radius = Arc(0, 1, 10, 0, 1, 0);
  zero_radius.start[0] = 3;
  zero_radius.start[1] = -2;
  EXPECT_THROW(ArcPieces(zero_radius, 1e-4, 1000), std::invalid_argument);
  EXPECT_THROW(ArcPieces(Arc(0, 1, 10, 0, 0, 0), 1e-4, 1000), std::invalid_argument);
  EXPECT_THROW(ArcPieces(Arc(0, 1, 10, 0, 1, 0), 0, 1000), std::invalid_argument);
  EXPECT_THROW(ArcPieces(Arc(0, 1, 1e6, 0, 200 * kPi, 0), 1e-6, 1000), std::invalid_argument);
}

}  // namespace
}  // namespace glidepath::host
