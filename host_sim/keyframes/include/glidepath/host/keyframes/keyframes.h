// Keyframes: a move given as "where the camera is at which second", made into a path and a profile.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/common/input_error.h"
#include "glidepath/host/geometry/path.h"
#include "glidepath/host/profiles/profile_spec.h"

namespace glidepath::host {

// One keyframe of a move: its time from the move's start, its position, whether the motion rests
// there, and the move's own tick round(t_s * tick_hz) at which the camera is exactly there.
struct Keyframe {
  double t_s = 0;
  Point at{};
  bool hold = false;
  uint32_t tick = 0;
};

// A keyframed move: the path through every keyframe (one piece per gap) and the table profile
// whose knots are the keyframes' (tick / K, arc length / L), K being the last keyframe's tick.
struct KeyframedMove {
  Path path;
  ProfileSpec profile;
  std::vector<Keyframe> frames;
};

// The most keyframes one move may have: one per profile piece the core holds, plus one.
inline constexpr std::size_t kMaxKeyframes = kMaxTablePoints;

// Reads a move's "keyframes" array and its optional "path" (the string "catmull-rom", centripetal,
// the default, or "linear"), timed at tick_hz. `move_pointer` is the move's ("/moves/3").
//   {"keyframes": [{"t_s": 0, "at": [0, 0]}, {"t_s": 4, "at": [300, 20], "hold": true}, ...]}
// The distance-time function is the monotone (Fritsch-Carlson) cubic through the knots, at rest
// on the first and last keyframe and on every one with "hold": true, moving everywhere else; a
// "linear" path also rests where it turns (a corner taken at speed is a velocity step).
// Throws InputError with the offending value's pointer for: keyframes not an array of 2 to
// kMaxKeyframes objects; unknown or missing keys; "at" not one finite number (magnitude <= 1e12)
// per axis; "hold" not a boolean; the first t_s not 0; t_s not increasing, or two keyframes on
// one tick; a keyframe at the position of the one before it (a pause is the move's dwell_s, or
// two moves); a move too long for the profile's resolution (at the keyframe, from
// FindTableProblem); "path" not one of the two strings.
KeyframedMove ParseKeyframes(const nlohmann::json& keyframes, const nlohmann::json* path_kind,
                             const std::string& file, const std::string& move_pointer, int axis_count,
                             uint32_t tick_hz);

// The error for an axis limit that a keyframed move breaks at its own tick `tick`: it names the
// keyframe that cannot be reached in time (the first after the tick, the last at the last tick:
// a limit broken on a keyframe's own tick is blamed on the leg that leaves it), at its pointer, with `what` (the planner's account of the limit) and what to change.
InputError KeyframeLimitError(const std::string& file, const std::string& move_pointer,
                              const std::vector<Keyframe>& frames, uint32_t tick, const std::string& what);

}  // namespace glidepath::host
