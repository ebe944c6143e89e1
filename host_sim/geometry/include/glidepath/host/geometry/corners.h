// Corners of a chain: where the tangent jumps between two pieces, so that motion through them at
// speed is a velocity step.
#pragma once

#include <cstddef>

#include "glidepath/host/geometry/path.h"

namespace glidepath::host {

// Below this change of direction (radians) a join is smooth; above it the velocity steps.
inline constexpr double kCornerAngle = 1e-7;

// The angle between the tangents at the end of piece i and the start of piece i + 1 (where C'
// vanishes at the join, the direction of C'' stands in for it).
double JoinAngle(const Path& path, std::size_t i);
// The same between the end of `before` and the start of `after`.
double JoinAngle(const CubicPiece& before, const CubicPiece& after, int axes);

// JoinAngle(path, i) > kCornerAngle.
bool IsCorner(const Path& path, std::size_t i);

}  // namespace glidepath::host
