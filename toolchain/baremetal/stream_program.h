// A fixed, synthetic motion program and the stream checksum, shared by the bare-metal stream
// check and its host twin (tests/toolchain/), so that every machine must print the same hash.
// It stands in for a plan until the firmware streams real plans through the planner stage.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/base/result.h"
#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/interpolator/interpolator.h"
#include "glidepath/interpolator/run_state.h"
#include "glidepath/segment/axis_cubic.h"
#include "glidepath/segment/segment.h"

#include "fnv1a64.h"

namespace glidepath::baremetal {

// FNV-1a, 64 bits, over the little-endian bytes of each setpoint: position, then velocity raw,
// axis by axis, tick by tick.
class StreamHash {
 public:
  void Add(Span<const AxisSetpoint> axes) {
    for (const AxisSetpoint& axis : axes) {
      hash_.AddInt32(axis.position);
      hash_.AddInt32(axis.velocity.raw());
    }
  }
  uint64_t value() const { return hash_.value(); }

 private:
  Fnv1a64 hash_;
};

// The program: kStreamAxes axes, kStreamSegments Hermite segments of varying length, each axis
// swinging between +-(700 i + 1000) counts with non-zero velocity at the joins, so that every
// segment has all three differences and the feed-forward changes sign.
inline constexpr int kStreamAxes = 6;
inline constexpr uint32_t kStreamSegments = 24;

// The ticks of segment k: 97 .. 311, never a round number.
constexpr uint32_t StreamSegmentTicks(uint32_t k) { return 97u + (k * 37u) % 215u; }

// Segment k, starting where the previous one ended (`start`, one position per axis).
template <int MaxAxes>
Result<Segment<MaxAxes>> MakeStreamSegment(uint32_t k, Span<const PositionQ32_32> start) {
  static_assert(MaxAxes >= kStreamAxes, "the stream program has six axes");
  Segment<MaxAxes> segment;
  segment.ticks = StreamSegmentTicks(k);
  segment.axis_count = static_cast<uint8_t>(start.size());
  segment.last = k + 1 == kStreamSegments;
  segment.tag = k;
  for (size_t i = 0; i < start.size(); ++i) {
    const int64_t amplitude = 1000 + 700 * static_cast<int64_t>(i);
    const int64_t target = (k % 2 == 0 ? amplitude : -amplitude) + static_cast<int64_t>(k) * 13;
    const Result<PositionQ32_32> end = PositionQ32_32::FromInteger(segment.last ? 0 : target);
    if (!end.ok()) return end.status();
    // Velocity at the end of segment k: a quarter count per tick, signs alternating by axis.
    const int64_t quarter = int64_t{1} << 30;
    const VelocityQ32_32 v1 = VelocityQ32_32::FromRaw(segment.last ? 0 : ((i + k) % 2 == 0 ? quarter : -quarter));
    const VelocityQ32_32 v0 = VelocityQ32_32::FromRaw(
        k == 0 ? 0 : ((i + k - 1) % 2 == 0 ? quarter : -quarter));
    const Result<AxisCubic> cubic = AxisCubic::FromHermite(start[i], v0, *end, v1, segment.ticks);
    if (!cubic.ok()) return cubic.status();
    segment.axes[i] = *cubic;
  }
  return segment;
}

// What the program streams on x86-64 (the first machine it ran on); every other machine must
// stream the same bytes.
inline constexpr uint64_t kStreamGoldenHash = 0x9d9e016be8b5842full;

using StreamInterpolator = Interpolator<kStreamAxes, 8>;

// The producer's step: queues segments while there is room. `next` counts the segments queued.
// Returns: kOk (the queue is full or the program is all queued); a builder's or TryPush's failure.
inline Status QueueStreamSegments(StreamInterpolator& interpolator, uint32_t& next) {
  while (next < kStreamSegments && interpolator.free_slots() > 0) {
    PositionQ32_32 start[kStreamAxes];
    for (int i = 0; i < kStreamAxes; ++i) start[i] = interpolator.producer_end(i);
    const Result<Segment<kStreamAxes>> segment = MakeStreamSegment<kStreamAxes>(next, start);
    if (!segment.ok()) return segment.status();
    GLIDEPATH_TRY(interpolator.TryPush(*segment));
    ++next;
  }
  return Status::Ok();
}

// Starts the program: every axis at 0, nothing queued.
// Returns: the interpolator's Reset codes.
inline Status ResetStream(StreamInterpolator& interpolator) {
  const PositionQ32_32 start[kStreamAxes] = {};
  return interpolator.Reset(start);
}

// The whole program in one loop, producer and consumer taking turns (the reference run).
// Returns: kOk with *hash and *ticks filled; a producer failure; kUnavailable on an underrun
// (which cannot happen here, as the queue is filled before every tick).
inline Status RunStreamInline(StreamInterpolator& interpolator, StreamHash* hash, uint64_t* ticks) {
  GLIDEPATH_TRY(ResetStream(interpolator));
  uint32_t next = 0;
  AxisSetpoint out[kStreamAxes];
  RunState state = RunState::kIdle;
  *ticks = 0;
  while (state != RunState::kFinished) {
    GLIDEPATH_TRY(QueueStreamSegments(interpolator, next));
    state = interpolator.Tick(out);
    if (state == RunState::kUnderrun) return Status::Unavailable();
    hash->Add(out);
    ++*ticks;
  }
  return Status::Ok();
}

}  // namespace glidepath::baremetal
