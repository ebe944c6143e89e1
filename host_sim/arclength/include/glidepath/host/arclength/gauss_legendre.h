// Gauss-Legendre rules on [-1, 1]: nodes and weights for 1 to kMaxGaussPoints points.
#pragma once

#include <vector>

namespace glidepath::host {

inline constexpr int kMaxGaussPoints = 64;

struct GaussRule {
  std::vector<double> nodes;    // ascending, in (-1, 1)
  std::vector<double> weights;  // positive, summing to 2
};

// The n-point rule (exact for polynomials of degree 2n - 1), computed once per n by Newton's
// method on the Legendre polynomial P_n. Throws std::invalid_argument for n outside
// 1..kMaxGaussPoints.
const GaussRule& GaussLegendreRule(int n);

// The n-point rule applied to f over [a, b]: (b - a)/2 * sum w_i f((b - a)/2 x_i + (b + a)/2),
// the change of variable written in the seed.
template <typename F>
double GaussIntegrate(const GaussRule& rule, double a, double b, F&& f) {
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  double sum = 0.0;
  for (std::size_t i = 0; i < rule.nodes.size(); ++i) sum += rule.weights[i] * f(half * rule.nodes[i] + mid);
  return half * sum;
}

}  // namespace glidepath::host
