// ParsePath: a scenario's `moves[i].path` object to a Path, with InputError for every bad value.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "glidepath/host/geometry/path.h"

namespace glidepath::host {

// Reads one path object. Every point or coefficient array holds exactly `axis_count` numbers in
// user units, one per axis, in the scenario's axis order. The forms:
//
//   {"type": "bezier", "points": [[x, y], ...]}        3n+1 control points, n >= 1 pieces
//   {"type": "catmull-rom", "points": [...], "alpha": 0.5}
//                                                      >= 2 points passed through; "alpha" is
//                                                      optional, in [0, 1], default 0.5 (centripetal)
//   {"type": "polyline", "points": [...]}              >= 2 points, straight pieces
//   {"type": "cubic", "pieces": [{"a": [...], "b": [...], "c": [...], "d": [...]}, ...]}
//                                                      power basis per piece and axis:
//                                                      C(u) = a u^3 + b u^2 + c u + d, u in [0, 1];
//                                                      a piece's "d" is where it starts and must
//                                                      equal the previous piece's a + b + c + d
//
// Throws InputError(file, pointer, message), pointer being `pointer` (the path object's own JSON
// pointer, e.g. "/moves/0/path") extended to the offending value, for: a value of the wrong JSON
// type; an unknown or missing key; an unknown "type"; too few points; a Bezier point count that
// is not 3n+1; a point or coefficient array whose length differs from axis_count; a number that
// is not finite or exceeds 1e12 in magnitude; "alpha" outside [0, 1]; a piece of zero length
// (consecutive points that coincide, within 1e-12 of the path's largest coordinate); a path of
// zero length; cubic pieces that do not meet. axis_count outside 1..kMaxAxes is a caller bug
// (std::invalid_argument).
Path ParsePath(const nlohmann::json& j, const std::string& file, const std::string& pointer, int axis_count);

}  // namespace glidepath::host
