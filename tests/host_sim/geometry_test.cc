// Path builders and evaluation: Bezier against de Casteljau, Catmull-Rom through its points with
// phantom ends, polylines, the join check, and InteriorSpeedMinima.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "glidepath/host/geometry/builders.h"
#include "glidepath/host/geometry/speed_minima.h"
#include "random_paths.h"

namespace glidepath::host {
namespace {

Point DeCasteljau(std::vector<Point> p, double u, int axes) {
  for (int level = 3; level > 0; --level) {
    for (int k = 0; k < level; ++k) {
      for (int i = 0; i < axes; ++i) p[k][i] = (1 - u) * p[k][i] + u * p[k + 1][i];
    }
  }
  return p[0];
}

TEST(Geometry, BezierMatchesDeCasteljau) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> x(-10, 10);
  for (int t = 0; t < 200; ++t) {
    const int axes = 1 + static_cast<int>(rng() % 8);
    std::vector<Point> points(7);
    for (Point& p : points) {
      for (int i = 0; i < axes; ++i) p[i] = x(rng);
    }
    const Path path = MakeBezierPath(axes, points);
    ASSERT_EQ(path.piece_count(), 2u);
    for (double u : {0.0, 0.3, 0.5, 0.9, 1.0}) {
      const Point expected = DeCasteljau({points[3], points[4], points[5], points[6]}, u, axes);
      const Point got = path.Position({1, u});
      for (int i = 0; i < axes; ++i) EXPECT_NEAR(got[i], expected[i], 1e-12);
    }
    const std::vector<Point> back = ControlPoints(path.piece(0), axes);
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < axes; ++i) EXPECT_NEAR(back[k][i], points[k][i], 1e-12);
    }
    // C'(0) = 3 (P1 - P0).
    EXPECT_NEAR(path.Derivative({0, 0.0})[0], 3 * (points[1][0] - points[0][0]), 1e-12);
  }
  EXPECT_THROW(MakeBezierPath(2, std::vector<Point>(5)), std::invalid_argument);
}

TEST(Geometry, CatmullRomPassesThroughItsPointsWithPhantomEnds) {
  const std::vector<Point> points = {{0, 0}, {1, 2}, {3, 3}, {4, 0}, {6, 1}};
  for (double alpha : {0.0, 0.5, 1.0}) {
    const Path path = MakeCatmullRomPath(2, points, alpha);
    ASSERT_EQ(path.piece_count(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      const Point start = path.Position({k, 0.0}), end = path.Position({k, 1.0});
      EXPECT_NEAR(start[0], points[k][0], 1e-12);
      EXPECT_NEAR(start[1], points[k][1], 1e-12);
      EXPECT_NEAR(end[0], points[k + 1][0], 1e-12);
      EXPECT_NEAR(end[1], points[k + 1][1], 1e-12);
    }
    // C1 in the knot parameter: C'_k(1) / dt_k = C'_(k+1)(0) / dt_(k+1), dt = |chord|^alpha.
    for (std::size_t k = 0; k + 1 < 4; ++k) {
      const double dt0 = std::pow(Distance(points[k], points[k + 1], 2), alpha);
      const double dt1 = std::pow(Distance(points[k + 1], points[k + 2], 2), alpha);
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(path.Derivative({k, 1.0})[i] / dt0, path.Derivative({k + 1, 0.0})[i] / dt1, 1e-12) << alpha;
      }
    }
  }
  // Uniform: the phantom 2 P0 - P1 makes the first tangent (P1 - P_-1) / 2 = P1 - P0.
  const Path uniform = MakeCatmullRomPath(2, points, 0.0);
  EXPECT_NEAR(uniform.Derivative({0, 0.0})[0], 1.0, 1e-12);
  EXPECT_NEAR(uniform.Derivative({0, 0.0})[1], 2.0, 1e-12);
  EXPECT_NEAR(uniform.Derivative({3, 1.0})[0], 2.0, 1e-12);  // Pn - P(n-1) = (2, 1)
  EXPECT_NEAR(uniform.Derivative({3, 1.0})[1], 1.0, 1e-12);
  // Two points: a straight, uniformly traversed line for every alpha.
  const Path two = MakeCatmullRomPath(2, {{0, 0}, {3, 4}});
  EXPECT_NEAR(two.Speed({0, 0.2}), 5.0, 1e-12);
  EXPECT_NEAR(two.Speed({0, 0.9}), 5.0, 1e-12);
  EXPECT_THROW(MakeCatmullRomPath(2, {{0, 0}, {0, 0}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW(MakeCatmullRomPath(2, points, 1.5), std::invalid_argument);
}

TEST(Geometry, CentripetalDoesNotLoopWhereUniformDoes) {
  // A short middle segment between long ones: the classic case for centripetal parameterization.
  // Uniform Catmull-Rom turns back on itself inside the middle piece (x' < 0: a loop); the
  // centripetal one keeps moving along the chord and overshoots it far less.
  const std::vector<Point> points = {{0, 0}, {10, 10}, {10.5, 10}, {20, 0}};
  const auto sweep = [&](double alpha, double* min_dx, double* max_y) {
    const Path path = MakeCatmullRomPath(2, points, alpha);
    *min_dx = INFINITY;
    *max_y = -INFINITY;
    for (int k = 0; k <= 1000; ++k) {
      *min_dx = std::min(*min_dx, path.Derivative({1, k / 1000.0})[0]);
      *max_y = std::max(*max_y, path.Position({1, k / 1000.0})[1]);
    }
  };
  double dx_uniform, y_uniform, dx_centripetal, y_centripetal;
  sweep(0.0, &dx_uniform, &y_uniform);
  sweep(kCentripetalAlpha, &dx_centripetal, &y_centripetal);
  EXPECT_LT(dx_uniform, 0.0);
  EXPECT_GT(dx_centripetal, 0.0);
  EXPECT_LT(y_centripetal - 10.0, 0.1 * (y_uniform - 10.0));
}

TEST(Geometry, PolylineAndJoinChecks) {
  const Path line = MakePolylinePath(3, {{0, 0, 0}, {1, 0, 0}, {1, 2, 2}});
  EXPECT_NEAR(line.Speed({1, 0.3}), std::sqrt(8.0), 1e-15);
  EXPECT_EQ(line.End()[2], 2.0);
  CubicPiece a, b;
  a.c[0] = 1.0;
  b.c[0] = 1.0;
  b.d[0] = 1.0 + 1e-6;  // does not start where a ends
  EXPECT_THROW(Path(1, {a, b}), std::invalid_argument);
  b.d[0] = 1.0 + 1e-12;  // within rounding: meets
  EXPECT_NO_THROW(Path(1, {a, b}));
  EXPECT_THROW(Path(1, {CubicPiece{}}), std::invalid_argument);  // constant: zero length
  EXPECT_THROW(Path(0, {a}), std::invalid_argument);
  EXPECT_THROW(Path(1, {}), std::invalid_argument);
  CubicPiece stray = a;
  stray.b[3] = 1.0;  // a coefficient past the axis count
  EXPECT_THROW(Path(2, {stray}), std::invalid_argument);
}

TEST(Geometry, SpeedMinimaFindCuspsAndOnlyMinima) {
  std::mt19937_64 rng(2);
  for (int t = 0; t < 200; ++t) {
    const int axes = 2 + static_cast<int>(rng() % 6);
    const CubicPiece cusp = testing::CuspPiece(rng, axes, 10.0);
    const std::vector<double> minima = InteriorSpeedMinima(cusp, axes);
    double slowest = INFINITY;
    for (double u : minima) {
      slowest = std::min(slowest, PieceSpeed(cusp, axes, u));
      // A minimum: slower than its neighbours.
      EXPECT_LE(PieceSpeed(cusp, axes, u), PieceSpeed(cusp, axes, u + 1e-6) + 1e-12);
      EXPECT_LE(PieceSpeed(cusp, axes, u), PieceSpeed(cusp, axes, u - 1e-6) + 1e-12);
    }
    EXPECT_LT(slowest, 1e-12);
  }
  const Path s_curve = MakeBezierPath(2, {{0, 0}, {1, 1}, {2, -1}, {3, 0}});
  const std::vector<double> s_minima = InteriorSpeedMinima(s_curve.piece(0), 2);
  ASSERT_EQ(s_minima.size(), 2u);  // where y' = 0; the speed there is 3, no cusp
  EXPECT_NEAR(s_curve.Speed({0, s_minima[0]}), 3.0, 1e-12);
  EXPECT_TRUE(InteriorSpeedMinima(MakePolylinePath(2, {{0, 0}, {1, 1}}).piece(0), 2).empty());
}

}  // namespace
}  // namespace glidepath::host
