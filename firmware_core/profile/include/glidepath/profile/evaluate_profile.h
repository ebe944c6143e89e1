// EvaluateProfile: s(tau) and ds/dtau of a validated profile, in integer arithmetic.
#pragma once

#include "glidepath/base/fixed.h"
#include "glidepath/base/result.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath {

// The profile at one normalized time: the formats the table stage takes.
struct ProfileSample {
  UnitQ2_30 s;         // in [0, 1]
  RateQ32_32 ds_dtau;  // >= 0, below 2^30 (ValidateProfile's bound)
};

// s and ds/dtau at tau. `profile` must have passed ValidateProfile (the arithmetic then cannot
// overflow) and tau must lie in [0, 1]; anything else is a bug (asserted). s(0) = 0 and
// s(1) = 1 exactly; pieces meet bit for bit in Q24.40 before s is rounded to Q2.30. A point on a
// breakpoint belongs to the piece that starts there. Cost: a binary search over the pieces and
// about six 64x64-bit products.
ProfileSample EvaluateProfile(ProfileView profile, UnitQ2_30 tau);

// d2s/dtau2 at tau, under EvaluateProfile's preconditions. It can exceed RateQ32_32 on a very
// narrow piece (it grows as 1 / width^2), hence the Result.
// Returns: the value; kOverflow when it does not fit RateQ32_32.
Result<RateQ32_32> EvaluateProfileCurvature(ProfileView profile, UnitQ2_30 tau);

}  // namespace glidepath
