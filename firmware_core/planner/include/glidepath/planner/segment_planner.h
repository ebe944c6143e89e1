// SegmentPlanner: the core planner stage, a plan's moves turned into Hermite segments one by one.
#pragma once

#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/base/status.h"
#include "glidepath/plan/move_storage.h"
#include "glidepath/plan/plan_reader.h"
#include "glidepath/planner/move_sampler.h"
#include "glidepath/segment/axis_cubic.h"

namespace glidepath {

// What a segment is, in Segment::tag: the move index in the low bits, and flags.
inline constexpr uint32_t kSegmentTagTrigger = uint32_t{1} << 31;  // the camera-trigger pulse is on
inline constexpr uint32_t kSegmentTagDwell = uint32_t{1} << 30;    // holding after the move
inline constexpr uint32_t kSegmentTagMoveMask = (uint32_t{1} << 30) - 1;

// Each call to Next() makes one segment, written axis by axis into a sink (the interpolator's
// queue slot itself: BeginPush, PushAxis per axis, CommitPush; no Segment is held): for a move, it
// samples the move at the segment's end tick (MoveSampler: one profile evaluation, one table
// lookup, one curve evaluation; for a segments move, the next knot read in the blob) and builds
// every axis's cubic Hermite from the previous boundary to it; for a dwell, a hold. The segment
// lengths are the plan's runs. Each segment starts exactly where the one before it ended
// (AxisCubic::end_position), as the interpolator requires, and aims at the exactly sampled point,
// so that rounding never accumulates. Bounded time per call, except the call that begins a move,
// which decodes that move (time proportional to its record).
template <int MaxAxes = kDefaultMaxAxes>
class SegmentPlanner {
 public:
  // Rewinds `reader` (which must be open) and decodes its first move into `move`. Both must
  // outlive the planner's use.
  // Returns: kOk; kInvalidArgument when the reader is not open or has more axes than MaxAxes;
  // the codes of PlanReader::NextMove; those of MoveSampler::Sample (PlanReader::ReadKnot for a
  // segments move) for the first move's start.
  [[nodiscard]] Status Start(PlanReader& reader, MoveStorage& move) {
    if (!reader.is_open() || reader.header().axis_count > static_cast<uint32_t>(MaxAxes)) {
      return Status::InvalidArgument();
    }
    reader_ = &reader;
    move_ = &move;
    axis_count_ = reader.header().axis_count;
    reader.Rewind();
    return BeginMove();
  }
  uint32_t axis_count() const { return axis_count_; }
  bool done() const { return phase_ == Phase::kDone; }

  // Makes the next segment into `sink`, which has Interpolator's producer calls: BeginPush(),
  // then PushAxis(cubic) for every axis in order, then CommitPush(tag, last) (last on the
  // program's final segment). The planner's state moves on only when BeginPush succeeded, and
  // the segment is committed only when everything after it could be prepared.
  // Returns:
  //   kOk     the segment is committed
  //   kEmpty  the program is complete
  //   kInvalidArgument  Start() was not called
  //   kUnavailable  a streamed plan's next move has not arrived: nothing was made; call again
  //   otherwise the codes of the sink's BeginPush (kFull, kUnavailable: nothing changed, call
  //   again) and PushAxis, MoveSampler::Sample, AxisCubic::FromHermite and PlanReader (for a plan
  //   that passed the host's certifier: none)
  template <typename Sink>
  [[nodiscard]] Status Next(Sink& sink) {
    if (reader_ == nullptr) return Status::InvalidArgument();
    if (phase_ == Phase::kDone) return Status::Empty();
    if (phase_ == Phase::kAwaitMove) GLIDEPATH_TRY(BeginMove());
    GLIDEPATH_TRY(sink.BeginPush());
    if (phase_ == Phase::kMove) return NextMoveSegment(sink);
    return NextHold(sink);
  }

 private:
  // kAwaitMove: the part before has ended and the next move's bytes have not arrived (streamed).
  enum class Phase : uint8_t { kMove, kTrigger, kDwell, kAwaitMove, kDone };

  Status BeginMove() {
    GLIDEPATH_TRY(reader_->NextMove(*move_));
    if (move_->kind() == PlanMoveKind::kCurve) sampler_.Start(*move_, axis_count_);
    j_ = 0;
    knot_ = 0;
    run_ = 0;
    repeats_left_ = 0;
    phase_ = Phase::kMove;
    MovePoint start;
    GLIDEPATH_TRY(Boundary(0, &start));
    KeepBoundaryVelocity(start);
    return Status::Ok();
  }

  void KeepBoundaryVelocity(const MovePoint& point) {
    // (a < MaxAxes too, checked in Start, so that the compiler sees it)
    for (uint32_t a = 0; a < axis_count_ && a < static_cast<uint32_t>(MaxAxes); ++a) {
      boundary_velocity_[a] = point.velocity[a];
    }
  }

  // The move's exact point and velocity at its tick j, the end of its knot_-th segment: sampled
  // on a curve move, read on a segments move.
  // Returns: kOk; the codes of MoveSampler::Sample or PlanReader::ReadKnot.
  Status Boundary(uint32_t j, MovePoint* out) {
    if (move_->kind() == PlanMoveKind::kCurve) return sampler_.Sample(j, out);
    for (uint32_t a = 0; a < axis_count_; ++a) {
      PlanKnot knot;
      GLIDEPATH_TRY(reader_->ReadKnot(*move_, knot_, a, &knot));
      out->position[a] = knot.position;
      out->velocity[a] = knot.velocity;
    }
    return Status::Ok();
  }

  bool IsFinalMove() const { return move_->index() + 1 == reader_->header().move_count; }

  // After the move's last segment, or the dwell's: the next part of the program.
  Status FinishPart() {
    if (phase_ == Phase::kMove && move_->trigger_ticks() > 0) {
      phase_ = Phase::kTrigger;
      hold_left_ = move_->trigger_ticks();
      return Status::Ok();
    }
    if ((phase_ == Phase::kMove || phase_ == Phase::kTrigger) &&
        move_->dwell_ticks() > move_->trigger_ticks()) {
      phase_ = Phase::kDwell;
      hold_left_ = move_->dwell_ticks() - move_->trigger_ticks();
      return Status::Ok();
    }
    if (IsFinalMove()) {
      phase_ = Phase::kDone;
      return Status::Ok();
    }
    const Status begun = BeginMove();
    if (begun != Status::Unavailable()) return begun;
    phase_ = Phase::kAwaitMove;  // the segment just made stands; the move begins when it arrives
    return Status::Ok();
  }

  // True when nothing follows the part now ending.
  bool NothingFollows(bool in_move) const {
    if (!IsFinalMove()) return false;
    if (in_move) return move_->dwell_ticks() == 0;
    return phase_ == Phase::kDwell || move_->dwell_ticks() == move_->trigger_ticks();
  }

  template <typename Sink>
  Status NextMoveSegment(Sink& sink) {
    if (repeats_left_ == 0) {
      PlanRun run;
      GLIDEPATH_TRY(reader_->ReadRun(*move_, run_, &run));
      ++run_;
      repeats_left_ = run.count;
      run_ticks_ = run.segment_ticks;
    }
    const uint32_t end_tick = j_ + run_ticks_;
    if (end_tick > move_->ticks() || end_tick < j_) return Status::CorruptData();
    MovePoint next;
    ++knot_;
    GLIDEPATH_TRY(Boundary(end_tick, &next));
    for (uint32_t a = 0; a < axis_count_; ++a) {
      const Result<AxisCubic> cubic =
          AxisCubic::FromHermite(sink.producer_end(static_cast<int>(a)), boundary_velocity_[a],
                                 next.position[a], next.velocity[a], run_ticks_);
      if (!cubic.ok()) return cubic.status();
      GLIDEPATH_TRY(sink.PushAxis(*cubic));
    }
    const uint32_t tag = move_->index() & kSegmentTagMoveMask;
    KeepBoundaryVelocity(next);
    j_ = end_tick;
    --repeats_left_;
    const bool move_done = j_ == move_->ticks();
    const bool last = move_done && NothingFollows(true);
    if (move_done) GLIDEPATH_TRY(FinishPart());
    return sink.CommitPush(tag, last);
  }

  template <typename Sink>
  Status NextHold(Sink& sink) {
    const uint32_t ticks = hold_left_ < kMaxSegmentTicks ? hold_left_ : kMaxSegmentTicks;
    for (uint32_t a = 0; a < axis_count_; ++a) {
      const Result<AxisCubic> hold =
          AxisCubic::FromDifferences(sink.producer_end(static_cast<int>(a)), 0, 0, 0, ticks);
      if (!hold.ok()) return hold.status();
      GLIDEPATH_TRY(sink.PushAxis(*hold));
    }
    const uint32_t tag = (move_->index() & kSegmentTagMoveMask) | kSegmentTagDwell |
                         (phase_ == Phase::kTrigger ? kSegmentTagTrigger : 0u);
    hold_left_ -= ticks;
    const bool last = hold_left_ == 0 && NothingFollows(false);
    if (hold_left_ == 0) GLIDEPATH_TRY(FinishPart());
    return sink.CommitPush(tag, last);
  }

  PlanReader* reader_ = nullptr;
  MoveStorage* move_ = nullptr;
  MoveSampler sampler_;
  uint32_t axis_count_ = 0;
  Phase phase_ = Phase::kDone;
  uint32_t j_ = 0;             // the move's tick at the last boundary
  uint32_t knot_ = 0;          // segments made in the move so far (a segments move's knot index)
  uint32_t run_ = 0;           // the next run to read
  uint32_t repeats_left_ = 0;  // segments left in the current run
  uint32_t run_ticks_ = 0;
  uint32_t hold_left_ = 0;  // ticks left in the trigger pulse or the dwell
  // The velocity sampled at j_ (Start refuses more axes than MaxAxes). Where the last segment
  // ended is the sink's producer_end(), not held twice.
  VelocityQ32_32 boundary_velocity_[static_cast<unsigned>(MaxAxes)] = {};
};

}  // namespace glidepath
