// InteriorSpeedMinima: sign changes of d/du |C'|^2, isolated on monotone intervals and bisected.
#include "glidepath/host/geometry/speed_minima.h"

#include <algorithm>
#include <cmath>

namespace glidepath::host {

namespace {

// g(u) = C'(u).C''(u) = A u^3 + B u^2 + C u + D (half the derivative of |C'|^2).
struct Cubic {
  double a = 0, b = 0, c = 0, d = 0;
  double operator()(double u) const { return ((a * u + b) * u + c) * u + d; }
};

// Real roots of p x^2 + q x + r inside (0, 1), by the cancellation-free form of the formula.
std::vector<double> QuadraticRootsInUnit(double p, double q, double r) {
  std::vector<double> roots;
  if (p == 0.0) {
    if (q != 0.0) roots.push_back(-r / q);
  } else {
    const double disc = q * q - 4.0 * p * r;
    if (disc >= 0.0) {
      const double t = -0.5 * (q + std::copysign(std::sqrt(disc), q));
      roots.push_back(t / p);
      if (t != 0.0) roots.push_back(r / t);
    }
  }
  std::vector<double> inside;
  for (double x : roots) {
    if (x > 0.0 && x < 1.0) inside.push_back(x);
  }
  std::sort(inside.begin(), inside.end());
  return inside;
}

// Bisects g on [lo, hi] where g(lo) <= 0 < g(hi), down to adjacent doubles.
double BisectRising(const Cubic& g, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (g(mid) <= 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::vector<double> InteriorSpeedMinima(const CubicPiece& piece, int axes) {
  Cubic g;
  for (int i = 0; i < axes; ++i) {
    const double a = piece.a[i], b = piece.b[i], c = piece.c[i];
    g.a += 18.0 * a * a;
    g.b += 18.0 * a * b;
    g.c += 4.0 * b * b + 6.0 * a * c;
    g.d += 2.0 * b * c;
  }
  // g is monotone between consecutive roots of g' = 3A u^2 + 2B u + C.
  std::vector<double> breaks = {0.0};
  for (double x : QuadraticRootsInUnit(3.0 * g.a, 2.0 * g.b, g.c)) breaks.push_back(x);
  breaks.push_back(1.0);
  std::vector<double> minima;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double lo = breaks[k], hi = breaks[k + 1];
    if (!(hi > lo) || !(g(lo) <= 0.0 && g(hi) > 0.0)) continue;
    const double u = BisectRising(g, lo, hi);
    // A minimum within rounding of an end is that end: no split needed.
    if (u > 1e-12 && u < 1.0 - 1e-12 && (minima.empty() || u > minima.back())) minima.push_back(u);
  }
  return minima;
}

}  // namespace glidepath::host
