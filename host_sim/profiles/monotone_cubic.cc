// Fritsch-Carlson monotone slopes: three-point means, then limited to the circle of radius 3.
#include "glidepath/host/profiles/monotone_cubic.h"

#include <cmath>

namespace glidepath::host {

std::vector<double> FritschCarlsonSlopes(const std::vector<TablePoint>& points,
                                         const std::vector<size_t>& rest_points) {
  const size_t n = points.size();
  std::vector<double> slopes(n, 0.0);
  if (n < 2) return slopes;
  std::vector<double> secant(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) {
    secant[k] = (points[k + 1].s - points[k].s) / (points[k + 1].tau - points[k].tau);
  }
  slopes[0] = secant[0];
  slopes[n - 1] = secant[n - 2];
  for (size_t k = 1; k + 1 < n; ++k) {
    // A flat neighbour forces a flat knot, or the cubic would overshoot into it.
    slopes[k] = (secant[k - 1] == 0 || secant[k] == 0) ? 0.0 : 0.5 * (secant[k - 1] + secant[k]);
  }
  for (const size_t k : rest_points) {
    if (k < n) slopes[k] = 0;
  }
  for (size_t k = 0; k + 1 < n; ++k) {
    if (secant[k] == 0) {
      slopes[k] = 0;
      slopes[k + 1] = 0;
      continue;
    }
    const double alpha = slopes[k] / secant[k];
    const double beta = slopes[k + 1] / secant[k];
    const double radius2 = alpha * alpha + beta * beta;
    if (radius2 > 9) {
      const double scale = 3 / std::sqrt(radius2);
      slopes[k] = scale * alpha * secant[k];
      slopes[k + 1] = scale * beta * secant[k];
    }
  }
  return slopes;
}

}  // namespace glidepath::host
