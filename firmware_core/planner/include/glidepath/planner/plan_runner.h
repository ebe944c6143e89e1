// PlanRunner: a plan blob streamed to setpoints, the planner stage feeding the interpolator.
#pragma once

#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/interpolator/interpolator.h"
#include "glidepath/interpolator/run_state.h"
#include "glidepath/plan/move_storage.h"
#include "glidepath/plan/plan_error.h"
#include "glidepath/plan/plan_reader.h"
#include "glidepath/planner/segment_planner.h"

namespace glidepath {

// What one tick was, besides its setpoints.
struct TickInfo {
  uint64_t tick = 0;  // 0 for the start position, then 1, 2, ...
  RunState state = RunState::kIdle;
  uint32_t move = 0;     // the move (or the dwell after it) this tick belongs to
  bool dwell = false;    // holding after a move
  bool trigger = false;  // the camera-trigger output should be on
};

// Everything a firmware needs to run a plan from flash, in fixed storage: the reader, one move's
// views (MoveStorage: the curve, table and profile records stay in the blob, read where they
// lie), the planner stage and the interpolator with its queue of QueueCapacity segments. Its RAM
// depends on MaxAxes and QueueCapacity only, whatever the plan.
//
// Contexts: Load() before anything runs; PlanStep()/Fill() in the main loop (the producer);
// Tick() in the tick interrupt (the consumer). The setpoints depend only on the plan and the tick
// index, never on when PlanStep() ran, as long as it keeps the queue from running dry (an
// underrun holds position and is counted by the interpolator).
template <int MaxAxes, uint32_t QueueCapacity>
class PlanRunner {
  static_assert(MaxAxes >= 1 && MaxAxes <= static_cast<int>(kMaxPlanAxes), "MaxAxes must be 1..8");

 public:
  using InterpolatorType = Interpolator<MaxAxes, QueueCapacity>;

  PlanRunner() = default;
  PlanRunner(const PlanRunner&) = delete;
  PlanRunner& operator=(const PlanRunner&) = delete;

  // Validates the whole plan, reads its first move and puts every axis at the start.
  // Returns: the codes of PlanReader::Open (kCorruptData), with `error` saying where; kFull when
  // the plan has more axes than MaxAxes (`error`: kCapacity at the header's axis count, byte 20);
  // kOverflow when the first move's
  // start cannot be sampled (SegmentPlanner::Start) and kOutOfRange when the start lies beyond
  // the interpolator's range, both for plans that pass validation but no certifier would write
  // (`error` then untouched).
  [[nodiscard]] Status Load(Span<const uint8_t> blob, PlanError* error = nullptr) {
    loaded_ = false;
    awaiting_first_move_ = false;
    GLIDEPATH_TRY(reader_.Open(blob, move_, error));
    return Begin(error);
  }

  // As Load, for a plan that arrives through `source` while it runs (a ChunkStream over a link:
  // plan_source.h), which must outlive the runner. Checks the header; each move is checked when
  // the planner stage reaches it, and the stream's end with the last (PlanReader::OpenStream).
  // The planner stage asks the source for each move's bytes when it begins the move, and takes
  // what else has arrived while the buffer has room; a move that has not arrived makes PlanStep
  // return kUnavailable, and if that lasts until the queue runs dry the interpolator underruns
  // (holds, zero velocity) and resumes when the move comes, as any underrun.
  // Returns: kOk; kUnavailable when the header or the first move has not arrived yet (call
  // again); kOutOfRange when the buffer cannot hold them; kCorruptData for a bad header, first
  // move or chunk (the source's fault() says which chunk fault); `error` says where for the
  // header and its chunks (kChunk; kCapacity), not for the first move; and the codes of Load for
  // the axes, kOverflow and kOutOfRange.
  [[nodiscard]] Status LoadStream(PlanByteSource& source, PlanError* error = nullptr) {
    loaded_ = false;
    // A retry after kUnavailable for the first move keeps the header already read (and released).
    if (!awaiting_first_move_ || reader_.source() != &source)
      GLIDEPATH_TRY(reader_.OpenStream(source, error));
    const Status begun = Begin(error);
    awaiting_first_move_ = begun == Status::Unavailable();
    return begun;
  }

  // Producer: plans and queues at most one segment, straight into the interpolator's queue
  // (it needs two free slots: a segment takes one, or two when wide, see Interpolator::Queued).
  // Returns:
  //   kOk     one segment queued
  //   kFull   the queue is full; call again after some ticks
  //   kEmpty  the whole program is queued
  //   kUnavailable  the interpolator was stopped (RequestStop, HoldNow): the plan ends there
  //                 and stays so (also in planner_status()) until Load(); or a streamed plan's
  //                 next move has not arrived yet (call again; nothing is lost)
  //   otherwise the planner's failure, which also stays in planner_status(); the interpolator
  //   then runs dry and holds (never for a plan the host certified). A streamed plan also fails
  //   here with kCorruptData for a bad chunk or move (the source's fault() says which chunk
  //   fault) and kOutOfRange for a move that cannot fit the buffer: no segment is made from
  //   them, the queued segments run out and the axes hold, as in any underrun.
  [[nodiscard]] Status PlanStep() {
    if (!loaded_) return Status::InvalidArgument();
    if (!planner_status_.ok()) return planner_status_;
    // A stop ends the plan: the planner's next segment would start at speed where the stop
    // left the axes at rest. Load() runs it again from its start.
    if (interpolator_.stop_requested() ||
        interpolator_.producer_generation() != loaded_generation_) {
      planner_status_ = Status::Unavailable();
      return planner_status_;
    }
    // Cheap when the queue is full, which is most calls from a main loop that polls.
    const Status made = planner_.Next(interpolator_);
    // kFull is refused before the planner moved on, and kUnavailable (a streamed move that has
    // not arrived, or a stop requested since the check above) too: call again.
    if (made.ok() || made == Status::Empty() || made == Status::Full() ||
        made == Status::Unavailable())
      return made;
    planner_status_ = made;
    return made;
  }

  // Producer: PlanStep() until the queue is full or the program is queued.
  // Returns: kOk (queue full or all queued); kUnavailable (a stop pending, or a streamed plan's
  // next move not arrived); a failure of PlanStep().
  [[nodiscard]] Status Fill() {
    for (;;) {
      const Status step = PlanStep();
      if (step.ok()) continue;
      if (step == Status::Full() || step == Status::Empty()) return Status::Ok();
      return step;
    }
  }

  // Consumer: the setpoints of the next tick into out[0 .. axis_count()). The first call gives
  // tick 0, the start position; each later call advances the interpolator by one tick.
  TickInfo Tick(Span<AxisSetpoint> out) {
    GLIDEPATH_ASSERT(loaded_ && out.size() == axis_count());
    // Every field set once, at the end: a default-constructed TickInfo costs a memset per tick.
    const uint64_t tick = next_tick_++;
    if (tick == 0) {
      for (uint32_t a = 0; a < axis_count(); ++a) {
        out[a].position =
            static_cast<int32_t>(interpolator_.position(static_cast<int>(a)).RoundToInteger());
        out[a].velocity = VelocityQ16_16::FromRaw(0);
      }
      return TickInfo{tick, interpolator_.state(), 0, false, false};
    }
    const RunState state = interpolator_.Tick(out);
    // A segment ran this tick while moving or stopping, or on the tick the program finished.
    const bool ran = state == RunState::kMoving || state == RunState::kStopping ||
                     (state == RunState::kFinished && !finished_seen_);
    if (state == RunState::kFinished) finished_seen_ = true;
    const uint32_t tag = interpolator_.tag();
    const bool dwell = ran && (tag & kSegmentTagDwell) != 0;
    const bool trigger = ran && state != RunState::kStopping && (tag & kSegmentTagTrigger) != 0;
    return TickInfo{tick, state, tag & kSegmentTagMoveMask, dwell, trigger};
  }

  uint32_t axis_count() const { return reader_.header().axis_count; }
  const PlanHeader& header() const { return reader_.header(); }
  PlanAxis axis(uint32_t i) const { return reader_.axis(i); }
  // The last tick of the program (header().total_ticks - 1); Tick() beyond it holds the end.
  uint64_t last_tick() const { return reader_.header().total_ticks - 1; }
  uint64_t next_tick() const { return next_tick_; }
  Status planner_status() const { return planner_status_; }
  InterpolatorType& interpolator() { return interpolator_; }
  const InterpolatorType& interpolator() const { return interpolator_; }

 private:
  // Load's and LoadStream's common part, once the reader is open.
  Status Begin(PlanError* error) {
    if (reader_.header().axis_count > static_cast<uint32_t>(MaxAxes)) {
      if (error != nullptr) *error = PlanError{Status::Full(), PlanField::kCapacity, 0, 0, 20};
      return Status::Full();
    }
    GLIDEPATH_TRY(planner_.Start(reader_, move_));
    PositionQ32_32 start[kMaxPlanAxes];
    for (uint32_t a = 0; a < axis_count(); ++a) start[a] = move_.start(a);  // move 0's
    GLIDEPATH_TRY(interpolator_.Reset(Span<const PositionQ32_32>(start, axis_count())));
    loaded_generation_ = interpolator_.producer_generation();
    next_tick_ = 0;
    finished_seen_ = false;
    planner_status_ = Status::Ok();
    loaded_ = true;
    return Status::Ok();
  }

  PlanReader reader_;
  MoveStorage move_;
  SegmentPlanner<MaxAxes> planner_;
  InterpolatorType interpolator_;
  // Widest first, so that no padding lies between them.
  uint64_t next_tick_ = 0;
  uint32_t loaded_generation_ = 0;  // the interpolator's stop generation at Load
  Status planner_status_;
  bool loaded_ = false;
  bool finished_seen_ = false;
  bool awaiting_first_move_ =
      false;  // LoadStream opened the stream; its first move had not arrived
};

}  // namespace glidepath
