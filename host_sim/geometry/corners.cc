// Corners of a chain: the angle between the tangents on either side of each join.
#include "glidepath/host/geometry/corners.h"

#include <algorithm>
#include <cmath>

namespace glidepath::host {

namespace {
double Norm(const Point& p, int axes) {
  double sum = 0;
  for (int i = 0; i < axes; ++i) sum += p[i] * p[i];
  return std::sqrt(sum);
}
}  // namespace

double JoinAngle(const Path& path, std::size_t i) {
  return JoinAngle(path.piece(i), path.piece(i + 1), path.axis_count());
}

double JoinAngle(const CubicPiece& before, const CubicPiece& after, int axes) {
  Point a = PieceDerivative(before, axes, 1.0), b = PieceDerivative(after, axes, 0.0);
  if (Norm(a, axes) == 0) a = PieceSecondDerivative(before, axes, 1.0);
  if (Norm(b, axes) == 0) b = PieceSecondDerivative(after, axes, 0.0);
  const double na = Norm(a, axes), nb = Norm(b, axes);
  if (na == 0 || nb == 0) return 0;
  double dot = 0;
  for (int k = 0; k < axes; ++k) dot += a[k] * b[k];
  return std::acos(std::clamp(dot / (na * nb), -1.0, 1.0));
}

bool IsCorner(const Path& path, std::size_t i) { return JoinAngle(path, i) > kCornerAngle; }

}  // namespace glidepath::host
