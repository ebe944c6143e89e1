// BuildProfile: a scenario's ProfileSpec made into its reference Profile, once the length is known.
#pragma once

#include "glidepath/host/profiles/profile.h"
#include "glidepath/host/profiles/profile_spec.h"

namespace glidepath::host {

// The Profile for `spec` (as ParseProfile returns it) on a move of `length` path units (used by
// trapezoid and scurve only, whose duration follows from it). Stretching for "fit" is the
// planner's: Profile::WithDuration. Throws std::invalid_argument for a spec ParseProfile would
// have refused, or a negative or non-finite length.
Profile BuildProfile(const ProfileSpec& spec, double length);

}  // namespace glidepath::host
