// Test helpers: small valid plans of straight moves built record by record, and blob surgery.
#pragma once

#include <cstdint>
#include <vector>

#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/profiles/encode_profile.h"
#include "glidepath/host/profiles/profile.h"
#include "glidepath/plan/crc32.h"

namespace glidepath::host::testing {

// A straight move between two points in counts (exact in Q40.24), constant speed, its ticks cut
// into equal segments of `segment_ticks` (the last run takes the remainder).
inline EncodedMove StraightMove(const std::vector<double>& from, const std::vector<double>& to, uint32_t ticks,
                                uint32_t segment_ticks, uint32_t dwell = 0, uint32_t trigger = 0) {
  EncodedMove move;
  move.ticks = ticks;
  move.dwell_ticks = dwell;
  move.trigger_ticks = trigger;
  move.piece_count = 1;
  for (std::size_t a = 0; a < from.size(); ++a) {
    CurveCoeffs c{};
    c.d = static_cast<int64_t>(from[a] * 16777216.0);
    c.c = static_cast<int64_t>(to[a] * 16777216.0) - c.d;
    move.curve.push_back(c);
  }
  // One span, one interval: u(s) = s exactly (a straight piece has constant parametric speed).
  ArcTableSpanDesc span{};
  span.piece = 0;
  span.first_entry = 0;
  span.interval_count = 1;
  span.s_begin = 0;
  span.s_end = int32_t{1} << 30;
  span.index_scale = uint64_t{1} << 33;
  span.interval_width = uint64_t{1} << 62;
  move.spans.push_back(span);
  move.entries.push_back(ArcTableEntry{0, 0, int64_t{1} << 32});
  move.entries.push_back(ArcTableEntry{int32_t{1} << 30, 0, int64_t{1} << 32});
  const ProfileDesc profile = EncodeProfile(Profile::Constant(1.0));
  move.profile_type = static_cast<ProfileType>(profile.type);
  move.profile_pieces.assign(profile.pieces, profile.pieces + profile.piece_count);
  const uint32_t whole = ticks / segment_ticks, rest = ticks % segment_ticks;
  if (whole > 0) move.runs.push_back(PlanRun{segment_ticks, whole});
  if (rest > 0) move.runs.push_back(PlanRun{rest, 1});
  return move;
}

// Two axes, two straight moves with a dwell and a trigger pulse after the first.
inline PlanContents TwoMovePlan() {
  PlanContents plan;
  plan.tick_hz = 1000;
  PlanAxis axis;
  plan.axes = {axis, axis};
  plan.moves.push_back(StraightMove({0, 0}, {1000, -400}, 100, 16, 10, 3));
  plan.moves.push_back(StraightMove({1000, -400}, {250, 50.5}, 37, 8));
  return plan;
}

// Recomputes the trailing CRC-32 after a deliberate change, so that deeper checks are reached.
inline void Reseal(std::vector<uint8_t>& blob) {
  const std::size_t n = blob.size() - 4;
  const uint32_t crc = Crc32::Of(Span<const uint8_t>(blob.data(), n));
  for (int i = 0; i < 4; ++i) blob[n + i] = static_cast<uint8_t>(crc >> (8 * i));
}

inline void PutU32(std::vector<uint8_t>& blob, std::size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) blob[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

inline uint32_t GetU32(const std::vector<uint8_t>& blob, std::size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(blob[at + i]) << (8 * i);
  return v;
}

}  // namespace glidepath::host::testing
