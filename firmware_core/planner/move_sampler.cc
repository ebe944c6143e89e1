// MoveSampler: the chain of fixed-point evaluations behind every segment boundary.
#include "glidepath/planner/move_sampler.h"

#include "glidepath/arclength/arc_table.h"
#include "glidepath/base/result.h"
#include "glidepath/base/wide.h"
#include "glidepath/curve/curve.h"
#include "glidepath/profile/evaluate_profile.h"

namespace glidepath {

namespace {

// du per tick as an int64 with as many fraction bits as fit: Q62 (below 2 units of u per tick,
// every move that crosses a piece in half a tick or more), and fewer only when a tiny piece
// passes within one tick (a 1e-3 unit piece of a 1444 unit chain: 72 per tick needs Q56).
// Never fewer than kMinFractionBits, so that the velocity's shift 24 + f - 32 is not negative.
struct DuPerTick {
  int64_t raw;
  int fraction_bits;
};

constexpr int kMostFractionBits = 62;
constexpr int kMinFractionBits = 8;

// *out gets the rate with the most fraction bits that fit.
// Returns:
//   ok         62 fraction bits whenever du per tick is below 2
//   kOverflow  du per tick is 2^55 or more (a piece crossed 2^55 times in one tick)
Status NarrowDuPerTick(Int128 du_per_tick_q64, DuPerTick* out) {
  for (int bits = kMostFractionBits; bits >= kMinFractionBits; --bits) {
    const Int128 narrowed = ShiftRightRound(du_per_tick_q64, 64 - bits);
    if (narrowed.FitsInt64()) {
      *out = DuPerTick{narrowed.ToInt64Unchecked(), bits};
      return Status::Ok();
    }
  }
  return Status::Overflow();
}

}  // namespace

void MoveSampler::Start(const MoveStorage& move, uint32_t axis_count) {
  GLIDEPATH_ASSERT(axis_count >= 1 && axis_count <= kMaxPlanAxes &&
                   axis_count == move.curve().axis_count());
  move_ = &move;
  axis_count_ = axis_count;
  span_hint_ = 0;
}

Status MoveSampler::Sample(uint32_t j, MovePoint* out) {
  if (move_ == nullptr) return Status::InvalidArgument();
  const uint32_t k = move_->ticks();
  if (j > k) return Status::InvalidArgument();
  // tau = j / K in Q2.30, rounded to nearest (j <= K < 2^32, so j * 2^30 fits 64 bits).
  const uint64_t tau_raw = ((uint64_t{j} << 30) + k / 2) / k;
  const UnitQ2_30 tau = UnitQ2_30::FromRaw(static_cast<int32_t>(tau_raw));
  const ProfileSample profile = EvaluateProfile(move_->profile(), tau);
  const Result<ArcPoint> found = move_->table().Lookup(profile.s, &span_hint_);
  if (!found.ok()) return found.status();
  const ArcPoint& point = *found;  // one checked access, not one per use

  const Curve& curve = move_->curve();
  GLIDEPATH_TRY(
      curve.Position(point.piece, point.u, Span<PositionQ32_32>(out->position, axis_count_)));

  // du per tick = du/ds * ds/dtau / K: Q32 * Q32 = Q64, divided by K.
  const Int128 du_per_tick_q64 = DivRound(MulS64(point.du_ds.raw(), profile.ds_dtau.raw()), k);
  DuPerTick rate;
  GLIDEPATH_TRY(NarrowDuPerTick(du_per_tick_q64, &rate));
  // counts per tick = dC/du (Q24) * du per tick (Q fraction_bits), to Q32. dC/du is evaluated
  // axis by axis here: Position has checked the piece and u, and no array of slopes is needed.
  for (uint32_t a = 0; a < axis_count_; ++a) {
    const CurveSlopeQ40_24 slope = EvaluateDerivative(curve.coeffs(point.piece, a), point.u);
    const Int128 v = ShiftRightRound(MulS64(slope.raw(), rate.raw), 24 + rate.fraction_bits - 32);
    if (!v.FitsInt64()) return Status::Overflow();
    out->velocity[a] = VelocityQ32_32::FromRaw(v.ToInt64Unchecked());
  }
  return Status::Ok();
}

}  // namespace glidepath
