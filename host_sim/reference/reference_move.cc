// The reference: arc-length inversion (random access and sequential) and the kinematics chain rule.
#include "glidepath/host/reference/reference_move.h"

#include <algorithm>
#include <cmath>

#include "glidepath/host/arclength/methods.h"
#include "glidepath/host/geometry/speed_minima.h"

namespace glidepath::host {

namespace {

// Below this parametric speed (relative to the piece's size) a point counts as a cusp.
double CuspSpeed(const CubicPiece& piece, int axes) {
  double scale = 0;
  for (int i = 0; i < axes; ++i) {
    scale = std::max({scale, std::fabs(piece.a[i]), std::fabs(piece.b[i]), std::fabs(piece.c[i])});
  }
  return 1e-12 * scale;
}

}  // namespace

ReferenceMove::ReferenceMove(const Path& path, const ArcLengthTable& table, const Profile& profile, double duration_s)
    : path_(&path), table_(&table), profile_(&profile), duration_s_(duration_s) {
  minima_.reserve(path.piece_count());
  for (const CubicPiece& piece : path.pieces()) minima_.push_back(InteriorSpeedMinima(piece, path.axis_count()));
}

void ReferenceMove::ArcAt(double tau, double* arc, double* arc_rate, double* arc_accel) const {
  const ProfileState s = profile_->Evaluate(tau);
  const double length = table_->length();
  *arc = length * s.s;
  *arc_rate = length * s.ds_dtau / duration_s_;
  *arc_accel = length * s.d2s_dtau2 / (duration_s_ * duration_s_);
}

ReferenceState ReferenceMove::Kinematics(ChainParam at, double arc, double arc_rate, double arc_accel) const {
  const int axes = path_->axis_count();
  const CubicPiece& piece = path_->piece(at.piece);
  ReferenceState out;
  out.at = at;
  out.arc = arc;
  out.position = PiecePosition(piece, axes, at.u);
  const Point d1 = PieceDerivative(piece, axes, at.u);
  const Point d2 = PieceSecondDerivative(piece, axes, at.u);
  double speed = std::sqrt(Dot(d1, d1, axes));
  Point tangent{};
  const double cusp = CuspSpeed(piece, axes);
  if (speed > cusp) {
    for (int i = 0; i < axes; ++i) tangent[i] = d1[i] / speed;
  } else {
    // At a zero of C' the direction of motion is that of C'' (the one-sided limit for growing u).
    const double norm = std::sqrt(Dot(d2, d2, axes));
    for (int i = 0; i < axes; ++i) tangent[i] = norm > 0 ? d2[i] / norm : 0.0;
    speed = cusp;
  }
  // d2C/dt2 = (C'' - T (T.C'')) (sigma' / |C'|)^2 + T sigma'': the normal part of C'' scaled by
  // the squared rate of u, plus the tangential acceleration.
  const double along = Dot(tangent, d2, axes);
  const double rate = arc_rate / speed;
  for (int i = 0; i < axes; ++i) {
    out.velocity[i] = tangent[i] * arc_rate;
    out.acceleration[i] = (d2[i] - tangent[i] * along) * rate * rate + tangent[i] * arc_accel;
  }
  return out;
}

ReferenceState ReferenceMove::At(double tau) const {
  double arc = 0, rate = 0, accel = 0;
  ArcAt(tau, &arc, &rate, &accel);
  return Kinematics(table_->ParamAt(arc), arc, rate, accel);
}

ReferenceCursor::ReferenceCursor(const ReferenceMove& move)
    : move_(move), tolerance_(1e-13 * std::max(1.0, move.length())) {}

double ReferenceCursor::LengthBetween(std::size_t piece, double u0, double u1) const {
  if (u1 == u0) return 0;
  const bool reversed = u1 < u0;
  const double a = reversed ? u1 : u0, b = reversed ? u0 : u1;
  const CubicPiece& p = move_.path().piece(piece);
  const int axes = move_.path().axis_count();
  double sum = 0, from = a;
  for (double split : move_.SpeedMinima(piece)) {
    if (split <= from || split >= b) continue;
    sum += AdaptiveGaussSmoothLength(p, axes, from, split).length;
    from = split;
  }
  sum += AdaptiveGaussSmoothLength(p, axes, from, b).length;
  return reversed ? -sum : sum;
}

// The x in piece `piece` with LENGTH(u, x) = delta (clamped to the piece); *length gets
// LENGTH(u, x). `rest` is the table's length from u to the piece's end, so that the exact rest is
// integrated only when the step may reach it.
double ReferenceCursor::Solve(std::size_t piece, double u, double delta, double rest, double* length) const {
  const CubicPiece& p = move_.path().piece(piece);
  const int axes = move_.path().axis_count();
  *length = 0;
  if (delta == 0) return u;
  double lo = delta > 0 ? u : 0.0, hi = delta > 0 ? 1.0 : u;
  if (delta > 0 && delta >= rest - 1e-6 * std::max(1.0, move_.length())) {
    const double exact_rest = LengthBetween(piece, u, 1.0);
    if (exact_rest <= delta) {
      *length = exact_rest;
      return 1.0;
    }
  }
  // Second-order start: u(sigma) ~ u + delta / |C'| - delta^2 (C'.C'') / (2 |C'|^4).
  Point d1 = PieceDerivative(p, axes, u);
  Point d2 = PieceSecondDerivative(p, axes, u);
  double speed2 = Dot(d1, d1, axes);
  const double cusp = CuspSpeed(p, axes);
  double x = 0.5 * (lo + hi);
  if (speed2 > cusp * cusp) {
    const double guess = u + delta / std::sqrt(speed2) - delta * delta * Dot(d1, d2, axes) / (2 * speed2 * speed2);
    if (guess > lo && guess < hi) x = guess;
  }
  for (int iteration = 0; iteration < 200; ++iteration) {
    *length = LengthBetween(piece, u, x);
    const double f = *length - delta;
    if (std::fabs(f) <= tolerance_) return x;
    if (f > 0) {
      hi = x;
    } else {
      lo = x;
    }
    d1 = PieceDerivative(p, axes, x);
    d2 = PieceSecondDerivative(p, axes, x);
    speed2 = Dot(d1, d1, axes);
    double next = lo - 1.0;
    if (speed2 > cusp * cusp) {
      // Newton with Halley's correction (f' = |C'|, f'' = C'.C'' / |C'|): cubic convergence, so
      // from a residual below 1e-4 of the step the next one is below 1e-12 of it and needs no
      // further integration to confirm.
      const double speed = std::sqrt(speed2);
      const double curvature = Dot(d1, d2, axes) / speed;
      next = x - 2 * f * speed / (2 * speed2 - f * curvature);
      if (next > lo && next < hi && std::fabs(f) <= 1e-4 * std::fabs(delta)) {
        *length = delta;
        return next;
      }
    }
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == x || hi - lo <= 1e-16) return x;
    x = next;
  }
  return x;
}

ReferenceState ReferenceCursor::Advance(double tau) {
  double arc = 0, rate = 0, accel = 0;
  move_.ArcAt(tau, &arc, &rate, &accel);
  const ArcLengthTable& table = move_.table();
  const std::size_t last = move_.path().piece_count() - 1;
  // Into the piece that holds `arc`, starting each new piece from its table length.
  while (at_.piece < last && arc >= table.PieceStart(at_.piece + 1)) {
    ++at_.piece;
    at_.u = 0;
    arc_ = table.PieceStart(at_.piece);
  }
  const double delta = arc - arc_;
  double step = 0;
  const double rest = table.PieceStart(at_.piece + 1) - arc_;
  const double u = Solve(at_.piece, at_.u, delta, rest, &step);
  arc_ += step;
  at_.u = u;
  return move_.Kinematics(at_, arc, rate, accel);
}

}  // namespace glidepath::host
