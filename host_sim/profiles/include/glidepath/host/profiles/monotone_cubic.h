// Fritsch-Carlson slopes: the knot derivatives of a monotone piecewise-cubic Hermite interpolant.
#pragma once

#include <vector>

#include "glidepath/host/profiles/profile_spec.h"

namespace glidepath::host {

// ds/dtau at each point, for points with strictly increasing tau and non-decreasing s: the mean
// of the neighbouring secants (one-sided at the ends), zero beside a flat interval, then scaled
// into Fritsch and Carlson's circle alpha^2 + beta^2 <= 9 on every interval, which makes each
// Hermite cubic non-decreasing. The interpolant is C1; its second derivative jumps at the knots.
// The points listed in `rest_points` get slope 0 before the scaling (which only shrinks slopes,
// so they stay 0 and the interpolant stays monotone): keyframes start, end and hold at rest.
std::vector<double> FritschCarlsonSlopes(const std::vector<TablePoint>& points,
                                         const std::vector<size_t>& rest_points = {});

}  // namespace glidepath::host
