// Interpolator: the fixed-tick inner loop that forward-differences queued segments into setpoints.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <atomic>

#include "glidepath/base/assert.h"
#include "glidepath/base/fixed.h"
#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/base/wide.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/interpolator/run_state.h"
#include "glidepath/segment/axis_cubic.h"
#include "glidepath/segment/segment.h"
#include "glidepath/segment_queue/segment_queue.h"

namespace glidepath {

// The longest controlled stop, in ticks (the tick counter's range): 71 minutes at 1 MHz.
inline constexpr uint64_t kMaxStopTicks = UINT32_MAX;

// Runs up to MaxAxes axes in lockstep from a queue of QueueCapacity segments.
//
// Contexts. The consumer side (Tick, RequestStop, HoldNow and the accessors marked "consumer")
// runs in one context, typically the tick interrupt. The producer side (TryPush, free_slots,
// stop_requested, AcknowledgeStop, producer_end) runs in one other context, typically the main
// loop's planner stage. Reset() runs while neither is active.
//
// Each Tick() moves every axis one tick along the current segment with three additions, and
// writes per axis the position rounded to counts and the velocity feed-forward: the central
// difference (P(k+1) - P(k-1)) / 2 of the same integer polynomial, which is the cubic's true
// derivative at k to within d3/6 raw units, rounded to VelocityQ16_16 and saturated only in
// segments that need it. A segment of N ticks gives N setpoints, P(1) .. P(N); P(0) is the
// previous segment's end. Work per tick is constant: at most one segment is started per tick.
//
// Controlled stop. RequestStop() discards the queue and decelerates every axis along its current
// velocity vector to rest within T = max_i ceil(|s_i| / a_i) ticks, s_i being the step each axis
// took last tick and a_i its limit in raw units (any a_i >= 1, 2^-32 counts per tick^2: every
// limit a plan can carry; 0 = unlimited). The steps fall from |s_i| to 0 in T + 1 falls of at
// most a_i each: every step lies between 0 and |s_i| (never larger than the one before, never
// reversed), all axes reach rest on the same tick, and each covers about |s_i| T / 2, which is
// s^2 / 2a for the limiting axis. Two integer profiles, per axis:
//  - the split one: a constant fall q_i = floor(|s_i| / T), the remainder r_i split over the
//    first and the last fall, when that first fall ceil((q_i + r_i) / 2) is within a_i and
//    T <= kMaxSegmentTicks (the cubic FromHermite(p, s, p + s T/2, 0, T) would aim at, built
//    with FromDifferences);
//  - otherwise the spread one: falls of q + 1, then q (q = floor(|s_i| / (T + 1)), as many q + 1
//    as the remainder), so that no fall exceeds ceil(|s_i| / (T + 1)) <= a_i however small a_i
//    is against T; its one change of fall is a phase boundary of the stop, not per-tick work.
// No division beyond a few 64-bit ones per axis, and no lattice rounding that could make a tiny
// step grow. A stop longer than kMaxStopTicks is carried out in kMaxStopTicks, harder than a_i.
//
// After a stop or HoldNow() the interpolator stays kStopped, discarding anything pushed before
// the producer saw the stop, until the producer calls AcknowledgeStop() (which tells it the rest
// position) and pushes a new plan starting there.
template <int MaxAxes = kDefaultMaxAxes, uint32_t QueueCapacity = 16>
class Interpolator {
  static_assert(MaxAxes >= 1 && MaxAxes <= 32, "MaxAxes must be 1..32");

 public:
  using SegmentType = Segment<MaxAxes>;
  static constexpr int kMaxAxes = MaxAxes;
  static constexpr uint32_t kQueueCapacity = QueueCapacity;

  Interpolator() = default;
  Interpolator(const Interpolator&) = delete;
  Interpolator& operator=(const Interpolator&) = delete;

  // Sets the axis count to start.size() and every axis at rest at its start position; empties
  // the queue and the counters. Call while neither side is running.
  // Returns:
  //   kOk.
  //   kInvalidArgument: start.size() is 0 or above MaxAxes.
  //   kOutOfRange: a position beyond +-kMaxPositionRaw.
  [[nodiscard]] Status Reset(Span<const PositionQ32_32> start) {
    if (start.empty() || start.size() > static_cast<size_t>(MaxAxes))
      return Status::InvalidArgument();
    for (const PositionQ32_32& p : start) {
      if (p.raw() > kMaxPositionRaw || p.raw() < -kMaxPositionRaw) return Status::OutOfRange();
    }
    axis_count_ = static_cast<int>(start.size());
    for (int i = 0; i < axis_count_; ++i) {
      axes_[i] = AxisState{start[static_cast<size_t>(i)].raw() + kRoundingBias, 0, 0, 0};
      producer_end_[i] = start[static_cast<size_t>(i)].raw();
      producer_step_[i] = 0;
    }
    push_axis_ = kNoPush;
    remaining_ = 0;
    stop_left_ = 0;
    last_ = false;
    tag_ = 0;
    state_ = RunState::kIdle;
    tick_count_ = underrun_ticks_ = 0;
    underrun_events_ = 0;
    queue_.DiscardAll();
    producer_generation_ = generation_;
    NoteAcknowledged(generation_);
    fresh_ = true;
    return Status::Ok();
  }

  // ---- Consumer side ----

  // One tick: writes out[i] for every axis (out.size() must be axis_count()) and reports the run
  // state. Never fails: bad segments are refused at TryPush.
  RunState Tick(Span<AxisSetpoint> out) {
    GLIDEPATH_ASSERT(out.size() == static_cast<size_t>(axis_count_));
    ++tick_count_;
    uint32_t left = remaining_;
    if (left == 0) {
      if (!(state_ == RunState::kStopping ? NextStopPhase() : StartNext())) {
        Hold(out.data());
        return state_;
      }
      left = remaining_;
    }
    remaining_ = --left;
    // This tick gives the motion's last setpoint: report where that leaves us.
    if (left == 0) {
      if (state_ == RunState::kStopping) {
        if (stop_left_ == 0) state_ = RunState::kStopped;
      } else if (last_) {
        state_ = RunState::kFinished;
      }
    }
    advance_(axes_, axis_count_, out.data());
    return state_;
  }

  // Starts a controlled stop (e-stop, limit switch): discards every queued segment and brings all
  // axes to rest as described above; a_max[i] is axis i's deceleration limit (raw, >= 0; 0 puts
  // no limit on that axis). At rest already (idle, underrun, finished, stopped), the stop is
  // immediate. Call in the consumer context.
  // Returns:
  //   kOk: stopping (or stopped), every axis within its limit.
  //   kInvalidArgument: a_max.size() != axis_count(), or a negative limit; nothing changed.
  //   kOutOfRange: stopping within a_max needs more than kMaxStopTicks ticks; the stop is
  //     carried out in kMaxStopTicks ticks, decelerating harder than a_max.
  //   kOverflow: the stopping distance would leave the position range; held at once instead.
  [[nodiscard]] Status RequestStop(Span<const AccelQ32_32> a_max) {
    const int n = axis_count_;
    if (a_max.size() != static_cast<size_t>(n)) return Status::InvalidArgument();
    for (const AccelQ32_32& a : a_max) {
      if (a.raw() < 0) return Status::InvalidArgument();
    }
    const bool moving = state_ == RunState::kMoving || state_ == RunState::kStopping;
    int64_t step[kAxes];
    uint64_t ticks = 0;
    for (int i = 0; i < n; ++i) {
      // The step just taken: D1 was advanced by the old D2, which is D2 - D3 now.
      step[i] = moving ? axes_[i].d1 - (axes_[i].d2 - axes_[i].d3) : 0;
      const uint64_t m = Magnitude(step[i]);
      const uint64_t a = static_cast<uint64_t>(a_max[static_cast<size_t>(i)].raw());
      const uint64_t t = m == 0 ? 0 : a == 0 ? 1 : m / a + (m % a != 0 ? 1u : 0u);
      if (t > ticks) ticks = t;
    }
    Status result = Status::Ok();
    if (ticks > kMaxStopTicks) {
      ticks = kMaxStopTicks;
      result = Status::OutOfRange();
    }
    queue_.DiscardAll();
    if (ticks == 0) {
      EnterStopped();
      return result;
    }
    const uint32_t t = static_cast<uint32_t>(ticks);
    StopAxis plan[kAxes];
    bool fits = true;
    for (int i = 0; i < n; ++i) {
      const Result<StopAxis> axis =
          PlanStopAxis(step[i], a_max[static_cast<size_t>(i)].raw(), position(i).raw(), t);
      if (!axis.ok()) {
        HoldNow();
        return axis.status();
      }
      plan[i] = *axis;
      fits = fits && axis->feed_forward_fits;
    }
    int64_t rest[kAxes];
    uint32_t first_phase = t;
    for (int i = 0; i < n; ++i) {
      axes_[i].d1 = plan[i].d1;
      axes_[i].d2 = plan[i].d2;
      axes_[i].d3 = 0;
      stop_switch_[i] = plan[i].switch_after;
      rest[i] = plan[i].rest;
      if (plan[i].switch_after != 0 && plan[i].switch_after < first_phase)
        first_phase = plan[i].switch_after;
    }
    remaining_ = first_phase;
    stop_elapsed_ = first_phase;
    stop_left_ = t - first_phase;
    advance_ = PickAdvance(fits);
    last_ = false;
    state_ = RunState::kStopping;
    Publish(rest);
    return result;
  }

  // Holds every axis where it is now, with zero velocity, and discards the queue: for a drive
  // that has failed, where moving the others on would break the path. Call in the consumer context.
  void HoldNow() {
    queue_.DiscardAll();
    EnterStopped();
  }

  // Consumer: the run state of the last Tick() (or of Reset/RequestStop/HoldNow since).
  RunState state() const { return state_; }
  // Consumer: ticks since Reset(); of those, ticks spent in underrun; and underruns begun.
  uint64_t tick_count() const { return tick_count_; }
  uint64_t underrun_ticks() const { return underrun_ticks_; }
  uint32_t underrun_events() const { return underrun_events_; }
  // Consumer: the exact position of axis i after the last tick, and the running segment's tag.
  PositionQ32_32 position(int axis) const {
    GLIDEPATH_ASSERT(axis >= 0 && axis < axis_count_);
    return PositionQ32_32::FromRaw(axes_[axis].position - kRoundingBias);
  }
  uint32_t tag() const { return tag_; }
  int axis_count() const { return axis_count_; }

  // ---- Producer side ----

  // Queues a segment. It must start exactly where the previously pushed one ends (after Reset:
  // the start position; after a stop: the rest position from AcknowledgeStop). It takes one
  // queue slot, or two when a difference does not fit the slot's 32 bits (see Queued).
  // Returns:
  //   kOk: queued.
  //   kUnavailable: a stop was requested and not yet acknowledged; nothing queued.
  //   kInvalidArgument: not well formed, the wrong axis count, or it does not start where the
  //     previous segment ends, or an in-place push was left unfinished; nothing queued.
  //   kFull: not enough free slots; try again after a tick.
  [[nodiscard]] Status TryPush(const SegmentType& segment) {
    if (stop_requested()) return Status::Unavailable();
    if (push_axis_ > 0) return Status::InvalidArgument();
    if (!segment.IsWellFormed() || segment.axis_count != axis_count_)
      return Status::InvalidArgument();
    bool wide = false;
    for (int i = 0; i < axis_count_; ++i) {
      const AxisCubic& axis = segment.axes[i];
      if (axis.start_position().raw() != producer_end_[i]) return Status::InvalidArgument();
      wide = wide || !Narrow(StepChange(i, axis)) || !Narrow(axis.d2()) || !Narrow(axis.d3());
    }
    Result<Queued*> first = queue_.TryReserve();
    if (!first.ok()) return first.status();
    Queued* high = nullptr;
    if (wide) {
      Result<Queued*> second = queue_.TryReserve(1);
      if (!second.ok()) return second.status();
      high = *second;
    }
    for (int i = 0; i < axis_count_; ++i) StoreAxis(**first, high, i, segment.axes[i]);
    Finish(**first, segment.ticks, segment.tag, segment.last, segment.FeedForwardFits(), wide);
    return Status::Ok();
  }

  // A segment written straight into the queue, axis by axis, with no Segment copy:
  // BeginPush(), then PushAxis() for axes 0 .. axis_count() - 1 in order, then CommitPush().
  // BeginPush needs two free slots (a difference that does not fit 32 bits takes the second one;
  // CommitPush publishes one or two). A push begun is finished or abandoned; once an axis is
  // written, an abandoned push has moved the chain, so pushing is refused until Reset() or a
  // stop's AcknowledgeStop().
  // Returns:
  //   kOk: the slots are reserved.
  //   kUnavailable: a stop was requested and not yet acknowledged.
  //   kInvalidArgument: an earlier push was abandoned after writing an axis.
  //   kFull: fewer than two free slots; try again after a tick.
  [[nodiscard]] Status BeginPush() {
    if (stop_requested()) return Status::Unavailable();
    if (push_axis_ > 0) return Status::InvalidArgument();
    if (free_slots() < 2) return Status::Full();
    push_axis_ = 0;
    push_wide_ = false;
    push_fits_ = true;
    return Status::Ok();
  }

  // The next axis's cubic; every axis must have the same ticks (1 .. kMaxSegmentTicks).
  // Returns:
  //   kOk.
  //   kInvalidArgument: no push begun, every axis already written, other ticks than axis 0's,
  //     or the cubic does not start where the axis's previous segment ends (nothing written).
  [[nodiscard]] Status PushAxis(const AxisCubic& axis) {
    if (push_axis_ < 0 || push_axis_ >= axis_count_) return Status::InvalidArgument();
    if (push_axis_ == 0) push_ticks_ = axis.ticks();
    if (axis.ticks() != push_ticks_ || axis.ticks() < 1 || axis.ticks() > kMaxSegmentTicks ||
        axis.start_position().raw() != producer_end_[push_axis_]) {
      return Status::InvalidArgument();
    }
    const int i = push_axis_;
    push_wide_ =
        push_wide_ || !Narrow(StepChange(i, axis)) || !Narrow(axis.d2()) || !Narrow(axis.d3());
    push_fits_ = push_fits_ && axis.feed_forward_fits();
    Result<Queued*> first = queue_.TryReserve();
    Result<Queued*> second = queue_.TryReserve(1);
    // BeginPush saw two free slots, and only the consumer frees more.
    GLIDEPATH_ASSERT(first.ok() && second.ok());
    StoreAxis(**first, *second, i, axis);
    ++push_axis_;
    return Status::Ok();
  }

  // Publishes the segment whose axes were all pushed, with its tag and last flag.
  // Returns: kOk; kInvalidArgument when not every axis was pushed (nothing published).
  [[nodiscard]] Status CommitPush(uint32_t tag, bool last) {
    if (push_axis_ != axis_count_) return Status::InvalidArgument();
    Result<Queued*> first = queue_.TryReserve();
    GLIDEPATH_ASSERT(first.ok());
    Finish(**first, push_ticks_, tag, last, push_fits_, push_wide_);
    return Status::Ok();
  }

  // Producer: how many queue slots are free now (at least); a segment takes one, or two when
  // wide.
  uint32_t free_slots() const { return queue_.capacity() - queue_.size(); }

  // Producer: true from RequestStop()/HoldNow() until the producer acknowledges (the consumer
  // knows from state()).
  bool stop_requested() const {
    return published_generation_.load(std::memory_order_acquire) != producer_generation_;
  }

  // Producer: takes note of the stop, writes the rest position (where the next segment must
  // start) to rest[0 .. axis_count), and lets TryPush() queue again. Segments pushed before are
  // discarded. May spin briefly while the consumer is publishing a stop: do not call it from an
  // interrupt that can preempt the consumer.
  // Returns:
  //   kOk.
  //   kInvalidArgument: rest.size() != axis_count().
  //   kEmpty: no stop to acknowledge; rest is left as it was.
  [[nodiscard]] Status AcknowledgeStop(Span<PositionQ32_32> rest) {
    if (rest.size() != static_cast<size_t>(axis_count_)) return Status::InvalidArgument();
    int64_t snapshot[kAxes] = {};
    uint32_t generation = 0;
    for (;;) {
      generation = published_generation_.load(std::memory_order_acquire);
      if ((generation & 1u) != 0) continue;  // being written
      for (int i = 0; i < axis_count_; ++i) {
        const uint64_t lo = rest_lo_[i].load(std::memory_order_relaxed);
        const uint64_t hi = rest_hi_[i].load(std::memory_order_relaxed);
        snapshot[i] = static_cast<int64_t>((hi << 32) | lo);
      }
      std::atomic_thread_fence(std::memory_order_acquire);
      if (published_generation_.load(std::memory_order_relaxed) == generation) break;
    }
    if (generation == producer_generation_) return Status::Empty();
    for (int i = 0; i < axis_count_; ++i) {
      producer_end_[i] = snapshot[i];
      producer_step_[i] = 0;  // the consumer loads the next segment's step from rest
      rest[static_cast<size_t>(i)] = PositionQ32_32::FromRaw(snapshot[i]);
    }
    push_axis_ = kNoPush;
    producer_generation_ = generation;
    NoteAcknowledged(generation);
    return Status::Ok();
  }

  // Producer: the stop generation last acknowledged (Reset takes the current one; +2 per stop
  // acknowledged), so that a producer can tell that a stop came between two of its calls.
  uint32_t producer_generation() const { return producer_generation_; }

  // Producer: where the next pushed segment must start on axis i.
  PositionQ32_32 producer_end(int axis) const {
    GLIDEPATH_ASSERT(axis >= 0 && axis < axis_count_);
    return PositionQ32_32::FromRaw(producer_end_[axis]);
  }

 private:
  static constexpr size_t kAxes = static_cast<size_t>(MaxAxes);

  // A queued segment as the tick needs it, in 12 bytes per axis: its start step D1 as the change
  // from the step the previous segment leaves (what the consumer's d1 holds when it loads this
  // one; 0 after a stop or Reset), D2 and D3, each as its low 32 bits, and the segment's ticks,
  // flags and tag (the start and end positions were checked at push and are not needed again;
  // which slots a stop left stale, the producer's acknowledgement says: DropStale). A segment whose
  // values all fit int32 (every real axis at 1 kHz or more: the change of step and D2 are an
  // acceleration per tick^2, D3 a jerk per tick^3, raw 2^-32 counts) takes one slot; otherwise it
  // is wide and the next slot holds the high 32 bits of each value. Either way Load() gets the same
  // int64 differences back, exactly.
  struct Queued {
    uint32_t words[kAxes][3];
    uint32_t ticks_flags = 0;  // ticks (bits 0..16) and the k*Flag bits below
    uint32_t tag = 0;
  };
  static constexpr uint32_t kTicksMask = (uint32_t{1} << 17) - 1;
  static constexpr uint32_t kLastFlag = uint32_t{1} << 31;
  static constexpr uint32_t kFitsFlag = uint32_t{1} << 30;
  static constexpr uint32_t kWideFlag = uint32_t{1} << 29;
  static constexpr int kNoPush = -1;

  static constexpr bool Narrow(int64_t v) { return v >= INT32_MIN && v <= INT32_MAX; }

  // Axis i's start step less the step its previous segment leaves, exact (two's complement).
  int64_t StepChange(int i, const AxisCubic& axis) const {
    return static_cast<int64_t>(static_cast<uint64_t>(axis.d1()) -
                                static_cast<uint64_t>(producer_step_[i]));
  }

  // Writes axis i into the slot (and the high words into `high`, when there is one) and moves
  // the producer's chain to the axis's end: its end position and its step after the last tick,
  // D1(N) = d1 + N d2 + C(N,2) d3, which fits int64 (AxisCubic bounds every step below 2^62),
  // so the wrapping sum below is exact.
  void StoreAxis(Queued& first, Queued* high, int i, const AxisCubic& axis) {
    const uint64_t values[3] = {static_cast<uint64_t>(StepChange(i, axis)),
                                static_cast<uint64_t>(axis.d2()), static_cast<uint64_t>(axis.d3())};
    for (int k = 0; k < 3; ++k) {
      first.words[i][k] = static_cast<uint32_t>(values[k]);
      if (high != nullptr) high->words[i][k] = static_cast<uint32_t>(values[k] >> 32);
    }
    const uint64_t n = axis.ticks();
    const uint64_t step_end = static_cast<uint64_t>(axis.d1()) +
                              n * static_cast<uint64_t>(axis.d2()) +
                              n * (n - 1u) / 2u * static_cast<uint64_t>(axis.d3());
    producer_step_[i] = static_cast<int64_t>(step_end);
    producer_end_[i] = axis.end_position().raw();
  }

  // Completes the reserved slot(s) and publishes them.
  void Finish(Queued& first, uint32_t ticks, uint32_t tag, bool last, bool fits, bool wide) {
    first.ticks_flags =
        ticks | (last ? kLastFlag : 0u) | (fits ? kFitsFlag : 0u) | (wide ? kWideFlag : 0u);
    first.tag = tag;
    push_axis_ = kNoPush;
    queue_.Commit(wide ? 2u : 1u);
  }

  static uint64_t Magnitude(int64_t v) {
    return v < 0 ? ~static_cast<uint64_t>(v) + 1u : static_cast<uint64_t>(v);
  }

  // Positions are stored plus 2^31 - 1, so that rounding to counts (to nearest, ties away from
  // zero) is one add and a shift: for q = P + 2^31 - 1, round(P / 2^32) = (q + [q >= 0]) >> 32.
  // Adding [q >= 0] can carry into bit 32 only when P's low word is exactly 2^31 (a tie), and
  // then q and P have the same sign. Logical shifts and a truncation give the same low 32 bits
  // as arithmetic ones and vectorize on every SIMD unit. |P| <= kMaxPositionRaw keeps q in range.
  static constexpr int64_t kRoundingBias = (int64_t{1} << 31) - 1;

  static constexpr uint64_t NonNegative(int64_t v) { return ~static_cast<uint64_t>(v) >> 63; }

  static constexpr int32_t RoundBiasedPosition(int64_t q) {
    return static_cast<int32_t>(
        static_cast<uint32_t>((static_cast<uint64_t>(q) + NonNegative(q)) >> 32));
  }

  // The feed-forward (s_prev + s_next) / 2 in Q16.16 is twice_step / 2^17, rounded the same way:
  // (v + 2^16 - 1 + [v >= 0]) >> 17, exact in the low 32 bits while |v| fits 2^48 (a segment
  // whose feed-forward fits). (Written with [v >= 0] rather than -[v < 0]: compilers turn the
  // latter into an arithmetic shift, which SSE2 lacks.)
  static constexpr int32_t RoundFeedForward(int64_t twice_step) {
    // 2^16 - 1 + [v >= 0] written as 2^16 - [v < 0]: one subtract of the sign bit on ARMv7-M.
    const uint64_t v =
        static_cast<uint64_t>(twice_step) +
        ((uint32_t{1} << 16) - static_cast<uint32_t>(static_cast<uint64_t>(twice_step) >> 63));
    return static_cast<int32_t>(static_cast<uint32_t>(v >> 17));
  }

#if defined(__thumb2__)
  // The two roundings on ARMv7-M with the carry flag: `subs` of the high word from 2^31 - 1 (in a
  // register: no such immediate) sets carry exactly when the value is >= 0, and `adcs` adds that
  // [v >= 0] in the same instruction as the bias, one instruction fewer each than the compiler's
  // sign extraction. Same results bit for bit (every stream hash of the Cortex-M stages).
  static int32_t LoopRoundBiasedPosition(int64_t q) {
    const uint32_t lo = static_cast<uint32_t>(static_cast<uint64_t>(q));
    const uint32_t hi = static_cast<uint32_t>(static_cast<uint64_t>(q) >> 32);
    uint32_t scratch, rounded;
    __asm__(
        "subs %[t], %[k], %[hi]\n\t"
        "adcs %[t], %[lo], #0\n\t"
        "adc %[r], %[hi], #0"
        : [t] "=&r"(scratch), [r] "=r"(rounded)
        : [k] "r"(uint32_t{INT32_MAX}), [hi] "r"(hi), [lo] "r"(lo)
        : "cc");
    return static_cast<int32_t>(rounded);
  }
  static int32_t LoopRoundFeedForward(int64_t twice_step) {
    uint32_t lo = static_cast<uint32_t>(static_cast<uint64_t>(twice_step));
    uint32_t hi = static_cast<uint32_t>(static_cast<uint64_t>(twice_step) >> 32);
    uint32_t scratch;
    __asm__(
        "subs %[t], %[k], %[hi]\n\t"
        "adcs %[lo], %[lo], %[m]\n\t"
        "adc %[hi], %[hi], #0"
        : [t] "=&r"(scratch), [lo] "+r"(lo), [hi] "+r"(hi)
        : [k] "r"(uint32_t{INT32_MAX}), [m] "r"((uint32_t{1} << 16) - 1u)
        : "cc");
    return static_cast<int32_t>((lo >> 17) | (hi << 15));
  }
#else
  static constexpr int32_t LoopRoundBiasedPosition(int64_t q) { return RoundBiasedPosition(q); }
  static constexpr int32_t LoopRoundFeedForward(int64_t v) { return RoundFeedForward(v); }
#endif

  static int32_t SaturatedFeedForward(int64_t twice_step) {
    const int64_t v = RoundShift(twice_step, 17);
    if (v > INT32_MAX) return INT32_MAX;
    if (v < INT32_MIN) return INT32_MIN;
    return static_cast<int32_t>(v);
  }

  // One axis's state: the biased position (kRoundingBias) and the three forward differences.
  struct AxisState {
    int64_t position;
    int64_t d1;
    int64_t d2;
    int64_t d3;
  };

  // The inner loop: three additions per axis, then rounding, for axes 0 .. axis_count_ (at least
  // one). Every value is loaded before any is stored, and the state and the output are marked
  // unaliased (a GCC/Clang extension). One loop whatever the axis count, one copy per
  // feed-forward kind: under -Os GCC keeps a loop even for a constant count, so a copy per count
  // (2 x MaxAxes of them, as before) costs flash and gains nothing (measured under QEMU -icount,
  // toolchain/README.md). The loop's shape is the one each architecture runs shortest.
  template <bool kSaturate>
  [[gnu::always_inline]] static void AdvanceAxis(AxisState& __restrict axis,
                                                 AxisSetpoint& __restrict out) {
    const int64_t p = axis.position, step = axis.d1, change = axis.d2, jerk = axis.d3;
    const int64_t next_position = p + step;
    const int64_t next_step = step + change;
    axis.position = next_position;
    axis.d1 = next_step;
    axis.d2 = change + jerk;
    out.position = LoopRoundBiasedPosition(next_position);
    out.velocity = VelocityQ16_16::FromRaw(kSaturate ? SaturatedFeedForward(step + next_step)
                                                     : LoopRoundFeedForward(step + next_step));
  }

  template <bool kSaturate>
  static void AdvanceAxes(AxisState* __restrict axes, int count, AxisSetpoint* __restrict out) {
#if defined(__thumb2__)
    // Counting down leaves ARMv7-M a register for the rounding constants: 30 instructions an
    // axis, where walking up by pointer spills (33).
    do {
      --count;
      AdvanceAxis<kSaturate>(axes[count], out[count]);
    } while (count != 0);
#else
    // Walking up by pointer is the shorter loop elsewhere (ARMv6-M: 75.7 instructions per
    // axis-tick, against 82.2 counting down).
    const AxisState* const end = axes + count;
    do {
      AdvanceAxis<kSaturate>(*axes++, *out++);
    } while (axes != end);
#endif
  }

  // The loop for a motion, picked when it starts: constant work per tick.
  using AdvanceFn = void (*)(AxisState*, int, AxisSetpoint*);
  static AdvanceFn PickAdvance(bool feed_forward_fits) {
    return feed_forward_fits ? &AdvanceAxes<false> : &AdvanceAxes<true>;
  }

  // One axis's controlled stop: its differences at the start, when its fall changes (after that
  // many ticks of the stop; 0: never; it changes to one less, SlowerFall), and where it comes to
  // rest.
  struct StopAxis {
    int64_t d1 = 0;
    int64_t d2 = 0;
    uint32_t switch_after = 0;
    int64_t rest = 0;
    bool feed_forward_fits = true;
  };

  // The profile of the class comment for an axis whose last step was `step`, limit a_raw (0:
  // none), at `position`, over t >= 1 ticks.
  // Returns: the profile; kOverflow when the rest position would leave +-kMaxPositionRaw.
  static Result<StopAxis> PlanStopAxis(int64_t step, int64_t a_raw, int64_t position, uint32_t t) {
    const uint64_t m = Magnitude(step);
    const bool negative = step < 0;
    const auto signed_of = [negative](uint64_t v) {
      return negative ? -static_cast<int64_t>(v) : static_cast<int64_t>(v);
    };
    StopAxis out;
    const uint64_t q = m / t;
    const uint64_t r = m - q * t;
    const uint64_t first = (q + r + 1) / 2;
    const uint64_t a = static_cast<uint64_t>(a_raw);
    if (t <= kMaxSegmentTicks && (a == 0 || first <= a)) {
      // Split: falls first, q (T - 1 times), q + r - first.
      out.d1 = signed_of(m - first);
      out.d2 = -signed_of(q);
      const Result<AxisCubic> profile =
          AxisCubic::FromDifferences(PositionQ32_32::FromRaw(position), out.d1, out.d2, 0, t);
      if (!profile.ok()) return profile.status();
      out.feed_forward_fits = profile->feed_forward_fits();
      out.rest = profile->end_position().raw();
      return out;
    }
    // Spread: T + 1 falls, the first r2 of them q2 + 1, the rest q2. The fall of tick k's update
    // is fall k + 1, so d2 switches to -q2 after r2 - 1 ticks.
    const uint64_t falls = uint64_t{t} + 1u;
    const uint64_t q2 = m / falls;
    const uint64_t r2 = m - q2 * falls;
    out.d1 = signed_of(m - q2 - (r2 > 0 ? 1u : 0u));
    out.d2 = -signed_of(r2 >= 2 ? q2 + 1u : q2);
    out.switch_after = r2 >= 2 ? static_cast<uint32_t>(r2 - 1u) : 0u;
    // After the switch the fall is q2, -signed_of(q2): SlowerFall(d2), not held per axis.
    // Distance = T m - sum over k = 1..T of the falls so far F(k) = q2 k + min(k, r2), exact.
    const uint64_t tt = t;
    const Int128 falls_sum =
        Add(MulU64(q2, tt * (tt + 1u) / 2u), Int128{0, r2 * (r2 + 1u) / 2u + r2 * (tt - r2)});
    const Int128 distance = Sub(MulU64(m, tt), falls_sum);
    const Int128 rest = Add(Int128::FromInt64(position), negative ? Negate(distance) : distance);
    if (rest > Int128::FromInt64(kMaxPositionRaw) || rest < Int128::FromInt64(-kMaxPositionRaw)) {
      return Status::Overflow();
    }
    out.rest = rest.ToInt64Unchecked();
    out.feed_forward_fits = m <= static_cast<uint64_t>(kMaxFeedForwardStepRaw);
    return out;
  }

  // A spread stop's d2 after its switch: its fall q2 + 1 (never 0 past a switch) less one.
  static constexpr int64_t SlowerFall(int64_t d2) { return d2 < 0 ? d2 + 1 : d2 - 1; }

  // The next phase of a spread stop: the axes whose fall changes now take their slower fall,
  // and the phase runs to the next such change or the stop's end. Always true (a stop phase is
  // always there while stop_left_ > 0, and Tick() calls this only then).
  // Kept out of Tick(): it runs once per phase of a stop, and inlined it would cost the hot path.
  [[gnu::noinline, gnu::cold]] bool NextStopPhase() {
    GLIDEPATH_ASSERT(stop_left_ > 0);
    uint32_t next = stop_elapsed_ + stop_left_;
    for (int i = 0; i < axis_count_; ++i) {
      if (stop_switch_[i] == stop_elapsed_) axes_[i].d2 = SlowerFall(axes_[i].d2);
      if (stop_switch_[i] > stop_elapsed_ && stop_switch_[i] < next) next = stop_switch_[i];
    }
    remaining_ = next - stop_elapsed_;
    stop_left_ -= remaining_;
    stop_elapsed_ = next;
    return true;
  }

  void Hold(AxisSetpoint* out) {
    if (state_ == RunState::kMoving) {
      state_ = RunState::kUnderrun;
      ++underrun_events_;
    }
    if (state_ == RunState::kUnderrun) ++underrun_ticks_;
    const int n = axis_count_;
    for (int i = 0; i < n; ++i) {
      out[i].position = RoundBiasedPosition(axes_[i].position);
      out[i].velocity = VelocityQ16_16::FromRaw(0);
    }
  }

  // Takes the next segment, once the slots a stop left stale are dropped.
  bool StartNext() {
    if (!fresh_ && !DropStale()) return false;
    const Result<const Queued*> front = queue_.Peek();
    if (!front.ok()) return false;
    const Queued& queued = **front;
    const uint32_t slots = (queued.ticks_flags & kWideFlag) != 0 ? 2u : 1u;
    const Result<const Queued*> high = queue_.Peek(1);
    GLIDEPATH_ASSERT(slots == 1 || high.ok());  // published together
    Load(queued, slots == 2 ? *high : nullptr);
    const Status dropped = queue_.DiscardFront(slots);  // the slots are the producer's again
    GLIDEPATH_ASSERT(dropped.ok());
    return true;
  }

  // Producer: every slot published before this point is stale for `generation` and later ones,
  // every one after it current for `generation` (a push begun before a stop may land after the
  // stop's DiscardAll, but never after the acknowledgement, which abandons any push begun).
  void NoteAcknowledged(uint32_t generation) {
    acked_published_.store(queue_.published_count(), std::memory_order_relaxed);
    acked_generation_.store(generation, std::memory_order_release);
  }

  // Consumer, after a stop: drops the slots published before the producer acknowledged it; true
  // once the acknowledgement of the current generation is seen (every slot after it is current).
  // What was published is read first: if the acknowledgement is not seen after it, none of it
  // came after the acknowledgement (its release is ordered before any later publication).
  [[gnu::noinline, gnu::cold]] bool DropStale() {
    const uint32_t published = queue_.published_count();
    const bool acknowledged = acked_generation_.load(std::memory_order_acquire) == generation_;
    const uint32_t stale_end =
        acknowledged ? acked_published_.load(std::memory_order_relaxed) : published;
    const Status dropped = queue_.DiscardFront(stale_end - queue_.dropped_count());
    GLIDEPATH_ASSERT(dropped.ok());
    fresh_ = acknowledged;
    return acknowledged;
  }

  // The segment's differences back, exactly: the start step from the step the consumer's d1
  // holds (the previous segment's last, or 0 at rest after a stop: the producer counts from 0
  // after AcknowledgeStop, and from Reset both are 0). One loop per width, so that the narrow
  // one (nearly every segment) stays short.
  void Load(const Queued& queued, const Queued* high) {
    const int n = axis_count_;
    const uint64_t keep = state_ == RunState::kStopped ? 0u : ~uint64_t{0};
    if (high == nullptr) {
      for (int i = 0; i < n; ++i) {
        const uint32_t* w = queued.words[i];
        const uint64_t change = static_cast<uint64_t>(int64_t{static_cast<int32_t>(w[0])});
        axes_[i].d1 = static_cast<int64_t>((static_cast<uint64_t>(axes_[i].d1) & keep) + change);
        axes_[i].d2 = static_cast<int32_t>(w[1]);
        axes_[i].d3 = static_cast<int32_t>(w[2]);
      }
    } else {
      for (int i = 0; i < n; ++i) {
        const uint32_t* w = queued.words[i];
        const uint32_t* h = high->words[i];
        const uint64_t change = (static_cast<uint64_t>(h[0]) << 32) | w[0];
        axes_[i].d1 = static_cast<int64_t>((static_cast<uint64_t>(axes_[i].d1) & keep) + change);
        axes_[i].d2 = static_cast<int64_t>((static_cast<uint64_t>(h[1]) << 32) | w[1]);
        axes_[i].d3 = static_cast<int64_t>((static_cast<uint64_t>(h[2]) << 32) | w[2]);
      }
    }
    remaining_ = queued.ticks_flags & kTicksMask;
    last_ = (queued.ticks_flags & kLastFlag) != 0;
    tag_ = queued.tag;
    advance_ = PickAdvance((queued.ticks_flags & kFitsFlag) != 0);
    state_ = RunState::kMoving;
  }

  void EnterStopped() {
    remaining_ = 0;
    stop_left_ = 0;
    last_ = false;
    state_ = RunState::kStopped;
    int64_t rest[kAxes];
    for (int i = 0; i < axis_count_; ++i) rest[i] = position(i).raw();
    Publish(rest);
  }

  // Publishes the rest position and a new stop generation as a sequence lock: odd while writing.
  void Publish(const int64_t* rest) {
    published_generation_.store(generation_ + 1u, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (int i = 0; i < axis_count_; ++i) {
      const uint64_t raw = static_cast<uint64_t>(rest[i]);
      rest_lo_[i].store(static_cast<uint32_t>(raw), std::memory_order_relaxed);
      rest_hi_[i].store(static_cast<uint32_t>(raw >> 32), std::memory_order_relaxed);
    }
    generation_ += 2u;
    fresh_ = false;  // until the producer acknowledges this generation (DropStale)
    published_generation_.store(generation_, std::memory_order_release);
  }

  // Consumer state. Each axis's forward-difference state lies together, so that the inner loop
  // walks one pointer (four double-word loads at fixed offsets on ARMv7-M).
  AxisState axes_[kAxes] = {};
  // The 64-bit counters next, so that no padding lies between the members.
  uint64_t tick_count_ = 0;
  uint64_t underrun_ticks_ = 0;
  uint32_t remaining_ = 0;  // ticks left in the running segment or stop phase
  // A spread stop's phases: ticks of the stop done at the current phase's end, ticks after it,
  // and per axis when its fall changes (ticks into the stop; 0: never; to SlowerFall of its d2).
  uint32_t stop_elapsed_ = 0;
  uint32_t stop_left_ = 0;
  uint32_t stop_switch_[kAxes] = {};
  int axis_count_ = 0;
  bool last_ = false;
  RunState state_ = RunState::kIdle;
  bool fresh_ = true;            // the producer's acknowledgement of the last stop seen (DropStale)
  AdvanceFn advance_ = nullptr;  // the loop for the running motion (set when it starts)
  uint32_t tag_ = 0;
  uint32_t underrun_events_ = 0;
  uint32_t generation_ = 0;  // even; +2 per stop

  // Shared, as 32-bit atomics only (Cortex-M0+): the stop generation and rest position (the
  // consumer's), the generation last acknowledged and the queue's published count then (the
  // producer's).
  std::atomic<uint32_t> published_generation_{0};
  std::atomic<uint32_t> acked_generation_{0};
  std::atomic<uint32_t> acked_published_{0};
  std::atomic<uint32_t> rest_lo_[kAxes] = {};
  std::atomic<uint32_t> rest_hi_[kAxes] = {};

  // Producer state: per axis where the chain ends and the step its last segment leaves; the
  // stop generation acknowledged; an in-place push (the next axis to write, or kNoPush), its
  // ticks and what its axes so far need.
  int64_t producer_end_[kAxes] = {};
  int64_t producer_step_[kAxes] = {};
  uint32_t producer_generation_ = 0;
  int push_axis_ = kNoPush;
  uint32_t push_ticks_ = 0;
  bool push_wide_ = false;
  bool push_fits_ = true;

  SegmentQueue<Queued, QueueCapacity> queue_;
};

}  // namespace glidepath
