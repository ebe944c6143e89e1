// Arcs as cubic pieces: the G2/G3 circles, spirals and helices of G-code within a stated bound.
#pragma once

#include <cstddef>
#include <vector>

#include "glidepath/host/geometry/path.h"

namespace glidepath::host {

// How far an arc's cubic pieces may be from the true arc, in counts of the finest axis it moves:
// the G-code reader's max_error is this over the largest counts_per_unit of the arc's axes.
inline constexpr double kArcToleranceCounts = 0.05;

// An arc in the plane of axes `first` and `second` about (center_first, center_second), from
// `start` to `end` (every axis), sweeping `sweep` radians (positive from `first` toward
// `second`; more than 2 pi for several turns). The radius goes linearly with the angle from
// |start - center| to |end - center| (G-code lets them differ by a small tolerance: a spiral),
// and every other axis moves linearly with the angle (a helix along the plane's third axis).
struct ArcSpec {
  int axes = 0;
  int first = 0;
  int second = 1;
  double center_first = 0;
  double center_second = 0;
  Point start{};
  Point end{};
  double sweep = 0;
};

// The arc as n pieces of equal angle theta <= pi/2. In the plane, each piece is the standard
// cubic (control points 4/3 tan(theta/4) r along the end tangents), whose radial deviation is
// exactly r (2/27) sin^6(theta/4) / cos^2(theta/4); n is the fewest that keeps it within half of
// `max_error` (units). The other axes are Hermite cubics with end slopes matched to the piece's
// angular rate (3 * 4/3 tan(theta/4) per unit parameter), and n is doubled until the whole
// deviation (ArcDeviation), sampled 64 times a piece, is within max_error: the helix's axial
// share and a spiral's radial drift are then bounded too (tests sample 1000 times a piece).
// The first piece starts exactly at `start`, the last ends exactly at `end`. Throws
// std::invalid_argument for a zero radius, a zero or non-finite sweep, a max_error that is not
// positive, or an arc needing more than `max_pieces` pieces.
std::vector<CubicPiece> ArcPieces(const ArcSpec& arc, double max_error, std::size_t max_pieces);

// The distance of `p` from the true arc's point at p's own angle (the in-plane angle unwrapped
// from the start along the sweep, `fraction` of it being where p is expected: 0 .. 1 across the
// arc, used only to pick the right turn of a multi-turn arc). What ArcPieces bounds.
double ArcDeviation(const ArcSpec& arc, const Point& p, double fraction);

}  // namespace glidepath::host
