// Seeded random chains for the arc-length tests: generic, cusped, nearly straight, zero-speed ends.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "glidepath/host/geometry/builders.h"
#include "glidepath/host/geometry/path.h"

namespace glidepath::host::testing {

enum class PieceKind { kGeneric, kCusp, kNearlyStraight, kZeroSpeedEnd, kBackAndForthLine, kStraight };

// A piece whose derivative is C'_i(u) = (u - u*)(p_i u + q_i): every axis stops at u*, a cusp.
inline CubicPiece CuspPiece(std::mt19937_64& rng, int axes, double scale) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), where(0.1, 0.9);
  const double us = where(rng);
  CubicPiece c;
  for (int i = 0; i < axes; ++i) {
    const double p = scale * unit(rng), q = scale * unit(rng);
    c.a[i] = p / 3.0;
    c.b[i] = (q - p * us) / 2.0;
    c.c[i] = -q * us;
  }
  return c;
}

inline CubicPiece RandomPiece(std::mt19937_64& rng, int axes, PieceKind kind) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double scale = std::pow(10.0, 2.0 * unit(rng));  // 0.01 .. 100 user units
  const auto point = [&] {
    Point p{};
    for (int i = 0; i < axes; ++i) p[i] = scale * unit(rng);
    return p;
  };
  switch (kind) {
    case PieceKind::kCusp:
      return CuspPiece(rng, axes, scale);
    case PieceKind::kNearlyStraight: {
      const Point a = point(), dir = point();
      Point p[4];
      const double t[4] = {0.0, 0.2 + 0.2 * unit(rng), 0.7 + 0.2 * unit(rng), 1.0};
      for (int k = 0; k < 4; ++k) {
        for (int i = 0; i < axes; ++i) p[k][i] = a[i] + t[k] * dir[i] + 1e-7 * scale * unit(rng);
      }
      return BezierPiece(p[0], p[1], p[2], p[3], axes);
    }
    case PieceKind::kZeroSpeedEnd: {
      const Point p0 = point(), p2 = point(), p3 = point();
      return (rng() & 1) ? BezierPiece(p0, p0, p2, p3, axes) : BezierPiece(p0, p2, p3, p3, axes);
    }
    case PieceKind::kBackAndForthLine: {
      // x(u) = dir * (u - u*)^2 (u + 1): along one line, stopping and turning back at u*.
      const Point dir = point();
      const double us = 0.2 + 0.6 * (0.5 + 0.5 * unit(rng));
      CubicPiece c;
      for (int i = 0; i < axes; ++i) {
        c.a[i] = dir[i];
        c.b[i] = dir[i] * (1.0 - 2.0 * us);
        c.c[i] = dir[i] * (us * us - 2.0 * us);
        c.d[i] = dir[i] * us * us;
      }
      return c;
    }
    case PieceKind::kStraight: {
      const Point p0 = point(), p3 = point();
      Point p1{}, p2{};
      for (int i = 0; i < axes; ++i) {
        p1[i] = p0[i] + (p3[i] - p0[i]) / 3.0;
        p2[i] = p0[i] + 2.0 * (p3[i] - p0[i]) / 3.0;
      }
      return BezierPiece(p0, p1, p2, p3, axes);
    }
    case PieceKind::kGeneric:
    default:
      return BezierPiece(point(), point(), point(), point(), axes);
  }
}

// A chain of 1..max_pieces pieces of random kinds, each moved to start where the last ended.
inline Path RandomChain(std::mt19937_64& rng, int axes, int max_pieces = 4) {
  const int pieces = 1 + static_cast<int>(rng() % max_pieces);
  std::vector<CubicPiece> chain;
  Point at{};
  for (int k = 0; k < pieces; ++k) {
    CubicPiece c = RandomPiece(rng, axes, static_cast<PieceKind>(rng() % 6));
    const Point start = c.d;
    for (int i = 0; i < axes; ++i) c.d[i] = at[i] + (c.d[i] - start[i]);
    at = PiecePosition(c, axes, 1.0);
    chain.push_back(c);
  }
  return Path(axes, chain);
}

}  // namespace glidepath::host::testing
