// Path builders: cubic Bezier control points, centripetal Catmull-Rom through points, polylines.
#pragma once

#include <vector>

#include "glidepath/host/geometry/path.h"

namespace glidepath::host {

// The Catmull-Rom default: centripetal (knot spacing |P(i+1) - P(i)|^0.5), which neither cusps nor
// self-intersects inside a piece.
inline constexpr double kCentripetalAlpha = 0.5;

// Cubic Bezier pieces from 3n+1 control points (n >= 1); consecutive pieces share an end point.
// Throws std::invalid_argument for another count or an invalid Path (see Path's constructor).
Path MakeBezierPath(int axes, const std::vector<Point>& points);

// Catmull-Rom through points P0..Pn (n >= 1), one piece per gap. Knots are spaced by
// |P(i+1) - P(i)|^alpha, alpha in [0, 1] (0 uniform, 0.5 centripetal, 1 chordal); the end pieces
// use the phantom points 2 P0 - P1 before the first point and 2 Pn - P(n-1) after the last.
// Throws std::invalid_argument for fewer than 2 points, alpha outside [0, 1], or two consecutive
// points that coincide.
Path MakeCatmullRomPath(int axes, const std::vector<Point>& points, double alpha = kCentripetalAlpha);

// Straight pieces between consecutive points (at least 2; consecutive points distinct).
Path MakePolylinePath(int axes, const std::vector<Point>& points);

// The power-basis piece of the Bezier curve with control points p0..p3.
CubicPiece BezierPiece(const Point& p0, const Point& p1, const Point& p2, const Point& p3, int axes);

// The four Bezier control points of a power-basis piece (the inverse of BezierPiece).
std::vector<Point> ControlPoints(const CubicPiece& piece, int axes);

}  // namespace glidepath::host
