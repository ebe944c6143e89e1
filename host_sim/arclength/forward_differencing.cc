// Arc length by forward differencing at uniform u (the seed's Remedy I): chords of a stepped cubic.
#include <cmath>
#include <stdexcept>

#include "glidepath/host/arclength/methods.h"

namespace glidepath::host {

ArcLengthResult ForwardDifferencingLength(const Path& path, int steps_per_piece) {
  if (steps_per_piece < 1) throw std::invalid_argument("forward differencing: steps_per_piece must be >= 1");
  const int axes = path.axis_count();
  const double delta = 1.0 / steps_per_piece;
  ArcLengthResult result;
  for (const CubicPiece& piece : path.pieces()) {
    // First, second and third differences of C at u = 0; the third is constant for a cubic. The
    // chord from C(u) to C(u + delta) is |dC(u)| itself, so the points need not be formed.
    Point d1{}, d2{}, d3{};
    for (int i = 0; i < axes; ++i) {
      const double a = piece.a[i] * delta * delta * delta, b = piece.b[i] * delta * delta, c = piece.c[i] * delta;
      d1[i] = a + b + c;
      d2[i] = 6.0 * a + 2.0 * b;
      d3[i] = 6.0 * a;
    }
    for (int step = 0; step < steps_per_piece; ++step) {
      double chord2 = 0.0;
      for (int i = 0; i < axes; ++i) {
        chord2 += d1[i] * d1[i];
        d1[i] += d2[i];
        d2[i] += d3[i];
      }
      result.length += std::sqrt(chord2);
    }
    result.evaluations += steps_per_piece + 1;  // every point C(k delta), k = 0..steps
  }
  return result;
}

}  // namespace glidepath::host
