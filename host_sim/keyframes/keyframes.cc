// ParseKeyframes: keyframe times and positions checked, then the path through them and the table
// profile whose knots put the camera at each keyframe on its tick.
#include "glidepath/host/keyframes/keyframes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "glidepath/host/arclength/arc_length_table.h"
#include "glidepath/host/geometry/builders.h"
#include "glidepath/host/profiles/table_check.h"
#include "glidepath/host/scenario/json_input.h"
#include "glidepath/host/scenario/timing.h"

namespace glidepath::host {

using nlohmann::json;

namespace {

constexpr double kMaxMagnitude = 1e12;

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

Point ReadPosition(const json& value, const std::string& file, const std::string& pointer, int axes) {
  if (!value.is_array()) throw InputError(file, pointer, "expected an array of one number per axis");
  if (value.size() != static_cast<std::size_t>(axes)) {
    throw InputError(file, pointer, "has " + std::to_string(value.size()) + " coordinates; the scenario has " +
                                        std::to_string(axes) + (axes == 1 ? " axis" : " axes"));
  }
  Point p{};
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string at = JsonPointerAppend(pointer, i);
    p[i] = NumberAt(value[i], file, at);
    if (std::fabs(p[i]) > kMaxMagnitude) throw InputError(file, at, "magnitude " + Number(p[i]) + " exceeds 1e12");
  }
  return p;
}

// One keyframe, checked against the one before it.
Keyframe ReadKeyframe(const json& value, const std::string& file, const std::string& pointer, int axes,
                      uint32_t tick_hz, const Keyframe* before) {
  const JsonFields fields(value, file, pointer, {"t_s", "at", "hold"});
  Keyframe frame;
  frame.t_s = fields.Number("t_s");
  frame.at = ReadPosition(fields.Get("at"), file, fields.PointerOf("at"), axes);
  frame.hold = fields.OptionalBool("hold").value_or(false);
  if (!before) {
    if (frame.t_s != 0) fields.Fail("t_s", "the first keyframe is the move's start: t_s must be 0");
    return frame;
  }
  if (!(frame.t_s > before->t_s)) {
    fields.Fail("t_s", "keyframe times must increase: " + Number(frame.t_s) + " s is not after the previous keyframe's " +
                           Number(before->t_s) + " s");
  }
  const double ticks = std::round(frame.t_s * tick_hz);
  if (!(ticks <= static_cast<double>(kMaxTicksPerPart))) {
    fields.Fail("t_s", "lasts more than " + std::to_string(kMaxTicksPerPart) + " ticks");
  }
  frame.tick = static_cast<uint32_t>(ticks);
  if (frame.tick == before->tick) {
    fields.Fail("t_s", "falls on the same tick (" + std::to_string(frame.tick) + " at " + std::to_string(tick_hz) +
                           " Hz) as the previous keyframe");
  }
  double scale = 1.0;
  for (int i = 0; i < axes; ++i) scale = std::max({scale, std::fabs(frame.at[i]), std::fabs(before->at[i])});
  if (Distance(frame.at, before->at, axes) <= 1e-12 * scale) {
    fields.Fail("at", "is where the previous keyframe is: to pause, end the move there with \"dwell_s\" and start "
                      "another");
  }
  return frame;
}

// Whether the straight legs into and out of keyframe k turn there (a corner, which a "linear"
// path can only take at rest: at speed it would be a velocity step).
bool TurnsAt(const std::vector<Keyframe>& frames, std::size_t k, int axes) {
  const double in = Distance(frames[k].at, frames[k - 1].at, axes);
  const double out = Distance(frames[k + 1].at, frames[k].at, axes);
  double cosine = 0;
  for (int i = 0; i < axes; ++i) {
    cosine += (frames[k].at[i] - frames[k - 1].at[i]) * (frames[k + 1].at[i] - frames[k].at[i]);
  }
  return cosine / (in * out) < 1 - 1e-12;
}

bool IsLinear(const json* path_kind) { return path_kind && path_kind->is_string() && path_kind->get<std::string>() == "linear"; }

Path KeyframePath(const std::vector<Keyframe>& frames, const json* path_kind, const std::string& file,
                  const std::string& move_pointer, int axes) {
  std::string kind = "catmull-rom";
  const std::string pointer = JsonPointerAppend(move_pointer, "path");
  if (path_kind) {
    if (!path_kind->is_string()) {
      throw InputError(file, pointer, "with keyframes, \"path\" is \"catmull-rom\" or \"linear\" (the path through them)");
    }
    kind = path_kind->get<std::string>();
  }
  std::vector<Point> points;
  for (const Keyframe& frame : frames) points.push_back(frame.at);
  if (kind == "catmull-rom") return MakeCatmullRomPath(axes, points, kCentripetalAlpha);
  if (kind == "linear") return MakePolylinePath(axes, points);
  throw InputError(file, pointer, "unknown keyframe path \"" + kind + "\" (expected \"catmull-rom\" or \"linear\")");
}

}  // namespace

KeyframedMove ParseKeyframes(const json& keyframes, const json* path_kind, const std::string& file,
                             const std::string& move_pointer, int axis_count, uint32_t tick_hz) {
  const std::string pointer = JsonPointerAppend(move_pointer, "keyframes");
  if (!keyframes.is_array()) throw InputError(file, pointer, "expected an array of keyframes");
  if (keyframes.size() < 2 || keyframes.size() > kMaxKeyframes) {
    throw InputError(file, pointer, "a move has 2 to " + std::to_string(kMaxKeyframes) + " keyframes, not " +
                                        std::to_string(keyframes.size()));
  }
  std::vector<Keyframe> frames;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    frames.push_back(ReadKeyframe(keyframes[k], file, JsonPointerAppend(pointer, k), axis_count, tick_hz,
                                  k == 0 ? nullptr : &frames.back()));
  }
  Path path = KeyframePath(frames, path_kind, file, move_pointer, axis_count);
  // The knots: tau on the keyframe's own tick of the move's K ticks, so that tick j of the move
  // (at tau = j / K) is exactly the keyframe's place; s the arc length there (one piece per gap).
  const ArcLengthTable lengths(path);
  const double ticks = frames.back().tick;
  ProfileSpec profile;
  profile.type = ProfileType::kTable;
  profile.duration_s = ticks / tick_hz;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double s = k + 1 == frames.size() ? 1.0 : lengths.PieceStart(k) / lengths.length();
    profile.points.push_back({k + 1 == frames.size() ? 1.0 : frames[k].tick / ticks, s});
    const bool corner = k > 0 && k + 1 < frames.size() && IsLinear(path_kind) && TurnsAt(frames, k, axis_count);
    if (k == 0 || k + 1 == frames.size() || frames[k].hold || corner) profile.rest_points.push_back(k);
  }
  if (const auto problem = FindTableProblem(profile.points)) {
    const std::string at = problem->point ? JsonPointerAppend(JsonPointerAppend(pointer, *problem->point), "t_s") : pointer;
    throw InputError(file, at, "the move is too long for the profile's resolution (" + problem->message + ")");
  }
  return KeyframedMove{std::move(path), std::move(profile), std::move(frames)};
}

InputError KeyframeLimitError(const std::string& file, const std::string& move_pointer,
                              const std::vector<Keyframe>& frames, uint32_t tick, const std::string& what) {
  std::size_t k = 1;
  while (k + 1 < frames.size() && frames[k].tick <= tick) ++k;
  return InputError(file, JsonPointerAppend(JsonPointerAppend(move_pointer, "keyframes"), k),
                    "keyframe " + std::to_string(k) + " (t_s " + Number(frames[k].t_s) + " s, after keyframe " +
                        std::to_string(k - 1) + " at " + Number(frames[k - 1].t_s) +
                        " s) cannot be met within the axis limits: " + what +
                        "; give it a later t_s or a nearer position");
}

}  // namespace glidepath::host
