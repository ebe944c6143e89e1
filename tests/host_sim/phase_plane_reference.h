// The independent reference for "optimal" moves in the tests: the velocity/acceleration-optimal
// duration by numerical integration of the phase plane on a fine grid (maximum-velocity curve by
// bisection, forward and backward passes), not the planner's reachability analysis.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "glidepath/host/arclength/arc_length_table.h"
#include "glidepath/host/geometry/corners.h"
#include "glidepath/host/geometry/path.h"
#include "glidepath/host/profiles/time_optimal.h"

namespace glidepath::host::phase_plane_reference {

struct Geometry {
  Point t{}, k{};  // dq/ds, d2q/ds2
};

inline Geometry GeometryAt(const CubicPiece& piece, int axes, double u) {
  const Point d1 = PieceDerivative(piece, axes, u), d2 = PieceSecondDerivative(piece, axes, u);
  double s2 = 0, dot = 0;
  for (int i = 0; i < axes; ++i) s2 += d1[i] * d1[i];
  const double speed = std::sqrt(s2);
  for (int i = 0; i < axes; ++i) dot += d1[i] * d2[i];
  Geometry g;
  for (int i = 0; i < axes; ++i) {
    g.t[i] = d1[i] / speed;
    g.k[i] = (d2[i] - g.t[i] * dot / speed) / s2;
  }
  return g;
}

// The range of path accelerations u with |k_i x + t_i u| <= a_i on every axis (lo > hi: none).
inline void AccelRange(const Geometry& g, int axes, const PathLimits& l, double x, double* lo, double* hi) {
  *lo = -INFINITY;
  *hi = INFINITY;
  for (int i = 0; i < axes; ++i) {
    if (std::fabs(g.t[i]) < 1e-12) {
      if (std::fabs(g.k[i]) * x > l.a_max[i]) *lo = INFINITY;
      continue;
    }
    const double a = (-l.a_max[i] - g.k[i] * x) / g.t[i], b = (l.a_max[i] - g.k[i] * x) / g.t[i];
    *lo = std::max(*lo, std::min(a, b));
    *hi = std::min(*hi, std::max(a, b));
  }
}

// The maximum-velocity curve by bisection on x (not the closed form the planner uses).
inline double MvcX(const Geometry& g, int axes, const PathLimits& l) {
  double top = l.v_path * l.v_path;
  for (int i = 0; i < axes; ++i) {
    if (std::fabs(g.t[i]) > 0) top = std::min(top, std::pow(l.v_max[i] / std::fabs(g.t[i]), 2));
  }
  double lo_u, hi_u;
  AccelRange(g, axes, l, top, &lo_u, &hi_u);
  if (lo_u <= hi_u) return top;
  double a = 0, b = top;
  for (int it = 0; it < 100; ++it) {
    const double m = 0.5 * (a + b);
    AccelRange(g, axes, l, m, &lo_u, &hi_u);
    (lo_u <= hi_u ? a : b) = m;
  }
  return a;
}

// From path speed ends.start to ends.end (rest to rest by default), stopping at corners: forward
// pass at the largest u, backward at the smallest, both clipped by the maximum-velocity curve, on
// `per_unit` grid points per unit of length (and at least 400 per piece). `caps` (optional): path
// speeds no motion may pass a place faster than, as (arc length, speed) pairs, each applied at the
// grid point nearest it.
inline double ReferenceDuration(const Path& path, const PathLimits& l, double per_unit,
                                const std::vector<std::pair<double, double>>& caps = {},
                                const PathEndSpeeds& ends = {}) {
  const int axes = path.axis_count();
  const ArcLengthTable table(path);
  std::vector<double> s;
  std::vector<Geometry> geo;
  std::vector<double> mvc;
  for (std::size_t p = 0; p < path.piece_count(); ++p) {
    const std::size_t n = std::max<std::size_t>(400, static_cast<std::size_t>(table.PieceLength(p) * per_unit));
    for (std::size_t k = 0; k <= n; ++k) {
      const double sk = table.PieceStart(p) + table.PieceLength(p) * k / n;
      const double u = k == 0 ? 0 : (k == n ? 1 : table.PieceParamAt(p, sk));
      s.push_back(sk);
      geo.push_back(GeometryAt(path.piece(p), axes, u));
      const bool stop =
          (k == 0 && ((p == 0 && ends.start == 0) || (p > 0 && IsCorner(path, p - 1)))) ||
          (k == n && ((p + 1 == path.piece_count() && ends.end == 0) ||
                      (p + 1 < path.piece_count() && IsCorner(path, p))));
      mvc.push_back(stop ? 0.0 : MvcX(geo.back(), axes, l));
    }
  }
  const std::size_t n = s.size();
  for (const auto& [at, v] : caps) {
    const std::size_t k = static_cast<std::size_t>(std::lower_bound(s.begin(), s.end(), at) - s.begin());
    for (const std::size_t near : {k == 0 ? k : k - 1, std::min(k, n - 1)}) mvc[near] = std::min(mvc[near], v * v);
  }
  std::vector<double> fwd(n), bwd(n);
  fwd[0] = ends.start * ends.start;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    double lo, hi;
    AccelRange(geo[k], axes, l, fwd[k], &lo, &hi);
    fwd[k + 1] = std::min(mvc[k + 1], std::max(0.0, fwd[k] + 2 * (s[k + 1] - s[k]) * std::max(hi, 0.0)));
  }
  bwd[n - 1] = std::min(mvc[n - 1], ends.end * ends.end);
  for (std::size_t k = n - 1; k-- > 0;) {
    double lo, hi;
    AccelRange(geo[k + 1], axes, l, bwd[k + 1], &lo, &hi);
    bwd[k] = std::min(mvc[k], std::max(0.0, bwd[k + 1] - 2 * (s[k + 1] - s[k]) * std::min(lo, 0.0)));
  }
  double t = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double x0 = std::min(fwd[k], bwd[k]), x1 = std::min(fwd[k + 1], bwd[k + 1]);
    if (s[k + 1] > s[k]) t += 2 * (s[k + 1] - s[k]) / (std::sqrt(x0) + std::sqrt(x1));
  }
  return t;
}

}  // namespace glidepath::host::phase_plane_reference
