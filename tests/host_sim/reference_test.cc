// reference/: the sequential cursor against the table's random-access inverse, and the chain-rule
// kinematics against finite differences of the positions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "glidepath/host/arclength/arc_length_table.h"
#include "glidepath/host/geometry/builders.h"
#include "glidepath/host/profiles/profile.h"
#include "glidepath/host/reference/reference_move.h"

namespace glidepath::host {
namespace {

double MaxGap(const Point& a, const Point& b, int axes) {
  double gap = 0;
  for (int i = 0; i < axes; ++i) gap = std::max(gap, std::fabs(a[i] - b[i]));
  return gap;
}

TEST(Reference, CursorAgreesWithTheTableInverse) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> coordinate(-100, 100);
  for (int trial = 0; trial < 12; ++trial) {
    const int axes = 1 + trial % 3;
    std::vector<Point> points(7);
    for (Point& p : points) {
      for (int i = 0; i < axes; ++i) p[i] = coordinate(rng);
    }
    if (trial % 4 == 1) points[2] = points[1];  // a Bezier piece starting at zero speed
    const Path path = trial % 2 ? MakeBezierPath(axes, points) : MakeCatmullRomPath(axes, points);
    const ArcLengthTable table(path);
    const Profile profile = trial % 3 ? Profile::Ease(0.2, 0.7, 1.0) : Profile::Accel(0.3, 0.6, 1.0);
    const ReferenceMove move(path, table, profile, 2.0);
    ReferenceCursor cursor(move);
    const int ticks = 3000;
    double worst = 0;
    for (int j = 0; j <= ticks; ++j) {
      const double tau = static_cast<double>(j) / ticks;
      worst = std::max(worst, MaxGap(cursor.Advance(tau).position, move.At(tau).position, axes));
    }
    EXPECT_LT(worst, 1e-9 * table.length()) << "trial " << trial;
  }
}

TEST(Reference, KinematicsMatchFiniteDifferences) {
  const std::vector<Point> points = {{0, 0}, {40, 0}, {80, 30}, {100, 90}};
  const Path path = MakeBezierPath(2, points);
  const ArcLengthTable table(path);
  const Profile profile = Profile::Ease(0.25, 0.75, 1.0);
  const double duration = 3.0;
  const ReferenceMove move(path, table, profile, duration);
  const double h = 1e-4;  // in tau
  for (double tau : {0.1, 0.3, 0.5, 0.62, 0.9}) {
    const ReferenceState s = move.At(tau);
    const Point before = move.At(tau - h).position, after = move.At(tau + h).position;
    for (int i = 0; i < 2; ++i) {
      const double velocity = (after[i] - before[i]) / (2 * h * duration);
      const double accel = (after[i] - 2 * s.position[i] + before[i]) / (h * duration * h * duration);
      EXPECT_NEAR(s.velocity[i], velocity, 1e-6 * (1 + std::fabs(velocity))) << tau;
      EXPECT_NEAR(s.acceleration[i], accel, 1e-3 * (1 + std::fabs(accel))) << tau;
    }
  }
}

}  // namespace
}  // namespace glidepath::host
