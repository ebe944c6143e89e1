// EncodeProfile: the reference profile in the core's fixed-point form, as the plan carries it.
#pragma once

#include <vector>

#include "glidepath/host/profiles/profile.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath::host {

// A profile's pieces as the plan carries them: any count up to kMaxPlanProfilePieces.
struct EncodedProfile {
  ProfileType type = ProfileType::kConstant;
  std::vector<ProfilePiece> pieces;
  ProfileView view() const { return ProfileView(type, Span<const ProfilePiece>(pieces.data(), pieces.size())); }
};

// The core's pieces of `profile`'s s(tau): breakpoints rounded to Q2.30; each polynomial piece
// as the cubic on its local x in [0, 1] that takes the profile's values and slopes at the rounded
// ends (in Q24.40: exact for closed forms of degree <= 3, so only rounding remains), and each
// ease piece keeps its sine shape with the amplitude between its rounded ends. Neighbours share
// their end values, so pieces meet bit for bit.
// Pieces narrower than one Q2.30 step vanish. The result passes ValidateProfile, and
// EvaluateProfile then matches profile.Evaluate within 2^-24 in s (tested: far less). The
// duration is not part of it (the plan carries each move's tick count). Throws std::logic_error
// if the result would not validate (a profile built other than by Profile's factories) or would
// have more than kMaxPlanProfilePieces pieces.
EncodedProfile EncodeProfilePieces(const Profile& profile);

// The same pieces in a fixed-capacity descriptor (hand-built plans, tests): throws
// std::logic_error beyond kMaxProfilePieces pieces.
ProfileDesc EncodeProfile(const Profile& profile);

}  // namespace glidepath::host
