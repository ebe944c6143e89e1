// ArcPieces: equal-angle cubic pieces of a circular, spiral or helical arc, within a stated bound.
#include "glidepath/host/gcode/arc_pieces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "glidepath/host/geometry/builders.h"

namespace glidepath::host {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kAxialSamples = 64;

double Radius(const ArcSpec& arc, const Point& p) {
  return std::hypot(p[arc.first] - arc.center_first, p[arc.second] - arc.center_second);
}

double Angle(const ArcSpec& arc, const Point& p) {
  return std::atan2(p[arc.second] - arc.center_second, p[arc.first] - arc.center_first);
}

// The true arc at `fraction` of its sweep (0 .. 1): radius and other axes linear in the angle.
Point ArcPoint(const ArcSpec& arc, double fraction) {
  const double r0 = Radius(arc, arc.start), r1 = Radius(arc, arc.end);
  const double angle = Angle(arc, arc.start) + arc.sweep * fraction;
  const double r = r0 + (r1 - r0) * fraction;
  Point p{};
  for (int i = 0; i < arc.axes; ++i) p[i] = arc.start[i] + (arc.end[i] - arc.start[i]) * fraction;
  p[arc.first] = arc.center_first + r * std::cos(angle);
  p[arc.second] = arc.center_second + r * std::sin(angle);
  return p;
}

// The in-plane tangent dP/d(angle) at `fraction`, for radius r (the spiral's radial term is
// left out: it is within the reader's tolerance of zero).
Point Tangent(const ArcSpec& arc, double fraction, double r) {
  const double angle = Angle(arc, arc.start) + arc.sweep * fraction;
  Point t{};
  t[arc.first] = -r * std::sin(angle);
  t[arc.second] = r * std::cos(angle);
  return t;
}

std::vector<CubicPiece> Build(const ArcSpec& arc, std::size_t n) {
  const double theta = arc.sweep / static_cast<double>(n);
  const double k = 4.0 / 3.0 * std::tan(theta / 4);
  // The cubic's angular rate at its ends, per unit parameter: |P1 - P0| * 3 / r = 3k.
  const double rate = 3 * k / theta;
  const double r0 = Radius(arc, arc.start), r1 = Radius(arc, arc.end);
  std::vector<CubicPiece> pieces;
  for (std::size_t i = 0; i < n; ++i) {
    const double fa = static_cast<double>(i) / n, fb = static_cast<double>(i + 1) / n;
    const Point a = i == 0 ? arc.start : ArcPoint(arc, fa);
    const Point b = i + 1 == n ? arc.end : ArcPoint(arc, fb);
    const Point ta = Tangent(arc, fa, r0 + (r1 - r0) * fa), tb = Tangent(arc, fb, r0 + (r1 - r0) * fb);
    Point c1 = a, c2 = b;
    for (int axis = 0; axis < arc.axes; ++axis) {
      if (axis == arc.first || axis == arc.second) {
        c1[axis] = a[axis] + k * ta[axis];
        c2[axis] = b[axis] - k * tb[axis];
      } else {
        // Hermite slope (b - a) * rate, as Bezier control points one third along it.
        const double slope = (b[axis] - a[axis]) * rate;
        c1[axis] = a[axis] + slope / 3;
        c2[axis] = b[axis] - slope / 3;
      }
    }
    pieces.push_back(BezierPiece(a, c1, c2, b, arc.axes));
  }
  return pieces;
}

double RadialBound(double radius, double theta) {
  const double s = std::sin(std::fabs(theta) / 4), c = std::cos(std::fabs(theta) / 4);
  return radius * (2.0 / 27.0) * std::pow(s, 6) / (c * c);
}

// The largest distance from the true arc, sampled (the in-plane part is RadialBound's).
double AxialDeviation(const ArcSpec& arc, const std::vector<CubicPiece>& pieces) {
  double worst = 0;
  const double n = static_cast<double>(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (int j = 1; j < kAxialSamples; ++j) {
      const double u = static_cast<double>(j) / kAxialSamples;
      worst = std::max(worst, ArcDeviation(arc, PiecePosition(pieces[i], arc.axes, u), (i + u) / n));
    }
  }
  return worst;
}

}  // namespace

double ArcDeviation(const ArcSpec& arc, const Point& p, double fraction) {
  // p's own angle, unwrapped to the turn nearest the expected one.
  const double expected = arc.sweep * fraction;
  double offset = Angle(arc, p) - Angle(arc, arc.start);
  offset += 2 * kPi * std::round((expected - offset) / (2 * kPi));
  const Point truth = ArcPoint(arc, offset / arc.sweep);
  double sum = 0;
  for (int i = 0; i < arc.axes; ++i) {
    if (i == arc.first || i == arc.second) continue;
    sum += (p[i] - truth[i]) * (p[i] - truth[i]);
  }
  const double radial = Radius(arc, p) - Radius(arc, truth);
  return std::sqrt(sum + radial * radial);
}

std::vector<CubicPiece> ArcPieces(const ArcSpec& arc, double max_error, std::size_t max_pieces) {
  const double r0 = Radius(arc, arc.start), r1 = Radius(arc, arc.end);
  if (!(r0 > 0) || !(r1 > 0)) throw std::invalid_argument("an arc needs a radius greater than 0");
  if (!std::isfinite(arc.sweep) || arc.sweep == 0) throw std::invalid_argument("an arc needs a sweep");
  if (!(max_error > 0)) throw std::invalid_argument("an arc's tolerance must be greater than 0");
  const double radius = std::max(r0, r1);
  std::size_t n = static_cast<std::size_t>(std::ceil(std::fabs(arc.sweep) / (kPi / 2) - 1e-12));
  n = std::max<std::size_t>(n, 1);
  while (RadialBound(radius, arc.sweep / static_cast<double>(n)) > max_error / 2) {
    if (++n > max_pieces) break;
  }
  for (;;) {
    if (n > max_pieces) {
      throw std::invalid_argument("the arc needs more than " + std::to_string(max_pieces) + " cubic pieces");
    }
    std::vector<CubicPiece> pieces = Build(arc, n);
    if (AxialDeviation(arc, pieces) <= max_error) {
      return pieces;
    }
    n *= 2;
  }
}

}  // namespace glidepath::host
