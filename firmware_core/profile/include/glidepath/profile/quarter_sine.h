// QuarterSine: sin(pi x / 2) on x in [0, 1] by a polynomial, in integers, for the ease profile.
#pragma once

#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath {

// The local coordinate of a piece, x in [0, 1] with 32 fraction bits.
using LocalQ32_32 = Fixed<int64_t, 32, units::Unitless>;

// sin(pi x / 2) for x in [0, 1] (clamped), as an odd polynomial of degree 11: a minimax (Remez)
// fit with S(0) = 0, S(1) = 1 exactly and S'(1) = 0, so that the ease pieces meet their
// neighbours bit for bit and never overshoot 1. Error below 5.4e-11 (34 bits; tested), and
// non-decreasing in x.
CoeffQ24_40 QuarterSine(LocalQ32_32 x);

}  // namespace glidepath
