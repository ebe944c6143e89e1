// Arc length by adaptive subdivision on chordal deviation (Approach II), with forced levels first.
#include <algorithm>
#include <stdexcept>
#include <vector>

#include "glidepath/host/arclength/methods.h"
#include "glidepath/host/geometry/speed_minima.h"

namespace glidepath::host {

namespace {

struct Interval {
  double a, b;
  Point ca, cb;
  int depth;
};

// A minimum of the speed below this fraction of the piece's control polygon length (its mean
// speed, roughly) counts as a zero.
constexpr double kSpeedZeroFraction = 1e-3;

}  // namespace

ArcLengthResult SubdivisionLength(const Path& path, const SubdivisionOptions& options) {
  if (options.min_depth < 0 || options.max_depth < options.min_depth || !(options.tolerance > 0.0)) {
    throw std::invalid_argument("subdivision: needs tolerance > 0 and 0 <= min_depth <= max_depth");
  }
  const int axes = path.axis_count();
  ArcLengthResult result;
  result.error_estimate = 0.0;
  for (const CubicPiece& piece : path.pieces()) {
    const Point start = PiecePosition(piece, axes, 0.0), end = PiecePosition(piece, axes, 1.0);
    result.evaluations += 2;
    // epsilon relative to the piece's size: its control polygon, an upper bound of its length.
    Point p1{}, p2{};
    for (int i = 0; i < axes; ++i) {
      p1[i] = piece.d[i] + piece.c[i] / 3.0;
      p2[i] = piece.d[i] + (2.0 * piece.c[i] + piece.b[i]) / 3.0;
    }
    const double epsilon =
        options.tolerance * (Distance(start, p1, axes) + Distance(p1, p2, axes) + Distance(p2, end, axes));
    // Where the speed vanishes the curve may turn back on itself, and a chord cannot see that (a
    // piece retracing a line has no chordal deviation at all): split there first.
    std::vector<double> bounds = {0.0};
    if (options.split_at_speed_zeros) {
      const double polygon = epsilon / options.tolerance;
      for (double u : InteriorSpeedMinima(piece, axes)) {
        if (PieceSpeed(piece, axes, u) <= kSpeedZeroFraction * polygon) bounds.push_back(u);
      }
    }
    bounds.push_back(1.0);
    std::vector<Interval> stack;
    Point ca = start;
    for (std::size_t k = 0; k + 1 < bounds.size(); ++k) {
      const Point cb = k + 2 == bounds.size() ? end : PiecePosition(piece, axes, bounds[k + 1]);
      if (k + 2 < bounds.size()) ++result.evaluations;
      stack.push_back({bounds[k], bounds[k + 1], ca, cb, 0});
      ca = cb;
    }
    std::reverse(stack.begin(), stack.end());
    // The seed's stack: [m, b] is pushed before [a, m], so that the intervals pop in order of u.
    while (!stack.empty()) {
      const Interval in = stack.back();
      stack.pop_back();
      const double m = 0.5 * (in.a + in.b);
      const Point cm = PiecePosition(piece, axes, m);
      ++result.evaluations;
      const double l1 = Distance(in.ca, cm, axes), l2 = Distance(cm, in.cb, axes), l3 = Distance(in.ca, in.cb, axes);
      const double deviation = l1 + l2 - l3;
      if (in.depth < options.min_depth || (deviation > epsilon && in.depth < options.max_depth)) {
        stack.push_back({m, in.b, cm, in.cb, in.depth + 1});
        stack.push_back({in.a, m, in.ca, cm, in.depth + 1});
      } else {
        result.length += l1 + l2;
        result.error_estimate += deviation;
      }
    }
  }
  return result;
}

}  // namespace glidepath::host
