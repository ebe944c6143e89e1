// EncodeProfile: the reference profile in the core's fixed-point form, as the plan carries it.
#pragma once

#include "glidepath/host/profiles/profile.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath::host {

// The core descriptor of `profile`'s s(tau): breakpoints rounded to Q2.30; each polynomial piece
// as the cubic on its local x in [0, 1] that takes the profile's values and slopes at the rounded
// ends (in Q24.40: exact for closed forms of degree <= 3, so only rounding remains), and each
// ease piece keeps its sine shape with the amplitude between its rounded ends. Neighbours share
// their end values, so pieces meet bit for bit.
// Pieces narrower than one Q2.30 step vanish. The result passes ValidateProfile, and
// EvaluateProfile then matches profile.Evaluate within 2^-24 in s (tested: far less). The
// duration is not part of it (the plan carries each move's tick count). Throws std::logic_error
// if the result would not validate (a profile built other than by Profile's factories).
ProfileDesc EncodeProfile(const Profile& profile);

}  // namespace glidepath::host
