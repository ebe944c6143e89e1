// InteriorSpeedMinima: where a piece's speed |C'(u)| has a local minimum inside (0, 1).
#pragma once

#include <vector>

#include "glidepath/host/geometry/path.h"

namespace glidepath::host {

// The u in (0, 1), ascending, where |C'(u)|^2 has a local minimum: the roots of its derivative
// 2 C'(u).C''(u) (a cubic) at which that derivative changes sign from - to +. Every interior zero
// of |C'| (a cusp: all components of C' vanish together) is such a minimum, and so is every point
// where the speed nearly vanishes; integrators split a piece there, since |C'| is smooth on each
// side but not across. Found robustly: the cubic's real roots are isolated between the roots of
// its own derivative and each is bisected to full precision; no root is missed or reported twice.
std::vector<double> InteriorSpeedMinima(const CubicPiece& piece, int axes);

}  // namespace glidepath::host
