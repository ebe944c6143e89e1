// Path builders: every path type becomes power-basis cubic pieces (the seed's form).
#include "glidepath/host/geometry/builders.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace glidepath::host {

CubicPiece BezierPiece(const Point& p0, const Point& p1, const Point& p2, const Point& p3, int axes) {
  CubicPiece piece;
  for (int i = 0; i < axes; ++i) {
    piece.d[i] = p0[i];
    piece.c[i] = 3.0 * (p1[i] - p0[i]);
    piece.b[i] = 3.0 * (p0[i] - 2.0 * p1[i] + p2[i]);
    piece.a[i] = (p3[i] - p0[i]) + 3.0 * (p1[i] - p2[i]);
  }
  return piece;
}

std::vector<Point> ControlPoints(const CubicPiece& piece, int axes) {
  std::vector<Point> points(4);
  for (int i = 0; i < axes; ++i) {
    points[0][i] = piece.d[i];
    points[1][i] = piece.d[i] + piece.c[i] / 3.0;
    points[2][i] = piece.d[i] + (2.0 * piece.c[i] + piece.b[i]) / 3.0;
    points[3][i] = piece.a[i] + piece.b[i] + piece.c[i] + piece.d[i];
  }
  return points;
}

Path MakeBezierPath(int axes, const std::vector<Point>& points) {
  if (points.size() < 4 || (points.size() - 1) % 3 != 0) {
    throw std::invalid_argument("bezier: needs 3n+1 control points, got " + std::to_string(points.size()));
  }
  std::vector<CubicPiece> pieces;
  for (std::size_t k = 0; k + 3 < points.size(); k += 3) {
    pieces.push_back(BezierPiece(points[k], points[k + 1], points[k + 2], points[k + 3], axes));
  }
  return Path(axes, std::move(pieces));
}

namespace {

// Point arithmetic over the first `axes` axes.
Point Combine(double wa, const Point& a, double wb, const Point& b, int axes) {
  Point r{};
  for (int i = 0; i < axes; ++i) r[i] = wa * a[i] + wb * b[i];
  return r;
}

// The tangent at p1 of the non-uniform Catmull-Rom spline through p0, p1, p2 with knot gaps
// dt01 and dt12, scaled to a piece parameter of unit length over [p1, p2] (the Barry-Goldman
// pyramid, differentiated).
Point CatmullRomTangent(const Point& p0, const Point& p1, const Point& p2, double dt01, double dt12,
                        double scale, int axes) {
  Point m{};
  for (int i = 0; i < axes; ++i) {
    m[i] = scale * ((p1[i] - p0[i]) / dt01 - (p2[i] - p0[i]) / (dt01 + dt12) + (p2[i] - p1[i]) / dt12);
  }
  return m;
}

}  // namespace

Path MakeCatmullRomPath(int axes, const std::vector<Point>& points, double alpha) {
  if (points.size() < 2) throw std::invalid_argument("catmull-rom: needs at least 2 points");
  if (!(alpha >= 0.0 && alpha <= 1.0)) throw std::invalid_argument("catmull-rom: alpha must be in [0, 1]");
  const std::size_t n = points.size() - 1;
  for (std::size_t k = 0; k < n; ++k) {
    if (!(Distance(points[k], points[k + 1], axes) > 0.0)) {
      throw std::invalid_argument("catmull-rom: points " + std::to_string(k) + " and " + std::to_string(k + 1) +
                                  " coincide");
    }
  }
  // Knots and phantom ends: q[0] and q[n + 2] are the reflections of P1 through P0 and of P(n-1)
  // through Pn.
  std::vector<Point> q(n + 3);
  for (std::size_t k = 0; k <= n; ++k) q[k + 1] = points[k];
  q[0] = Combine(2.0, points[0], -1.0, points[1], axes);
  q[n + 2] = Combine(2.0, points[n], -1.0, points[n - 1], axes);
  std::vector<double> gap(n + 2);  // gap[k] = |q[k+1] - q[k]|^alpha
  for (std::size_t k = 0; k + 1 < q.size(); ++k) {
    gap[k] = std::pow(Distance(q[k], q[k + 1], axes), alpha);  // > 0: checked above
  }
  std::vector<CubicPiece> pieces;
  for (std::size_t k = 0; k < n; ++k) {
    const Point& p0 = q[k];
    const Point& p1 = q[k + 1];
    const Point& p2 = q[k + 2];
    const Point& p3 = q[k + 3];
    const double dt12 = gap[k + 1];
    const Point m1 = CatmullRomTangent(p0, p1, p2, gap[k], dt12, dt12, axes);
    const Point m2 = CatmullRomTangent(p1, p2, p3, dt12, gap[k + 2], dt12, axes);
    CubicPiece piece;
    for (int i = 0; i < axes; ++i) {
      piece.d[i] = p1[i];
      piece.c[i] = m1[i];
      piece.b[i] = 3.0 * (p2[i] - p1[i]) - 2.0 * m1[i] - m2[i];
      piece.a[i] = 2.0 * (p1[i] - p2[i]) + m1[i] + m2[i];
    }
    pieces.push_back(piece);
  }
  return Path(axes, std::move(pieces));
}

Path MakePolylinePath(int axes, const std::vector<Point>& points) {
  if (points.size() < 2) throw std::invalid_argument("polyline: needs at least 2 points");
  std::vector<CubicPiece> pieces;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    CubicPiece piece;
    for (int i = 0; i < axes; ++i) {
      piece.d[i] = points[k][i];
      piece.c[i] = points[k + 1][i] - points[k][i];
    }
    pieces.push_back(piece);
  }
  return Path(axes, std::move(pieces));
}

}  // namespace glidepath::host
