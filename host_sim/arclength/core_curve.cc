// ToCoreCurve: a path in user units to Q40.24 coefficients in counts, joins exact.
#include <cmath>
#include <stdexcept>
#include <string>

#include "glidepath/host/arclength/compact_table.h"

namespace glidepath::host {

namespace {

constexpr double kQ24 = 16777216.0;

std::int64_t ToQ24(double counts, std::size_t piece, int axis) {
  const double raw = std::round(counts * kQ24);
  if (!(std::fabs(raw) <= static_cast<double>(CurveCoeffs::kMaxMagnitudeRaw))) {
    throw std::range_error("piece " + std::to_string(piece) + ", axis " + std::to_string(axis) + ": a coefficient of " +
                           std::to_string(counts) + " counts exceeds the core's 2^35");
  }
  return static_cast<std::int64_t>(raw);
}

}  // namespace

CoreCurve ToCoreCurve(const Path& path, const std::vector<double>& counts_per_unit) {
  const int axes = path.axis_count();
  if (counts_per_unit.size() != static_cast<std::size_t>(axes)) {
    throw std::invalid_argument("ToCoreCurve: " + std::to_string(counts_per_unit.size()) + " counts_per_unit for " +
                                std::to_string(axes) + " axes");
  }
  for (double k : counts_per_unit) {
    if (!(k > 0.0 && std::isfinite(k))) throw std::invalid_argument("ToCoreCurve: counts_per_unit must be finite and > 0");
  }
  CoreCurve curve;
  curve.desc = CurveDesc{static_cast<std::uint32_t>(path.piece_count()), static_cast<std::uint32_t>(axes)};
  if (curve.desc.Validate() != Status::Ok()) throw std::range_error("ToCoreCurve: too many pieces for one move");
  const std::size_t n = path.piece_count();
  curve.coeffs.resize(n * axes);
  for (std::size_t p = 0; p < n; ++p) {
    const CubicPiece& piece = path.piece(p);
    for (int i = 0; i < axes; ++i) {
      const double k = counts_per_unit[i];
      CurveCoeffs& c = curve.coeffs[p * axes + i];
      c.b = ToQ24(piece.b[i] * k, p, i);
      c.c = ToQ24(piece.c[i] * k, p, i);
      c.d = ToQ24(piece.d[i] * k, p, i);
      // The end: the next piece's start (already the same point within the path's join check),
      // or for the last piece its own end; a absorbs the rounding of b, c and d.
      const double end = p + 1 < n ? path.piece(p + 1).d[i] : PiecePosition(piece, axes, 1.0)[i];
      c.a = ToQ24(end * k, p, i) - c.b - c.c - c.d;
      const double drift = std::fabs(static_cast<double>(c.a) - piece.a[i] * k * kQ24);
      if (drift > kQ24 * (1e-6 + 1e-8 * k * (std::fabs(end) + std::fabs(piece.a[i])))) {
        throw std::logic_error("ToCoreCurve: piece " + std::to_string(p) + " does not end where the next begins");
      }
      if (c.Validate() != Status::Ok()) {
        throw std::range_error("piece " + std::to_string(p) + ", axis " + std::to_string(i) +
                               ": the curve leaves the int32 count range (or a coefficient exceeds 2^35 counts)");
      }
    }
  }
  return curve;
}

}  // namespace glidepath::host
