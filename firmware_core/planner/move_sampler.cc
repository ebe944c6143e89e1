// MoveSampler: the chain of fixed-point evaluations behind every segment boundary.
#include "glidepath/planner/move_sampler.h"

#include "glidepath/arclength/arc_table.h"
#include "glidepath/base/wide.h"
#include "glidepath/curve/curve.h"
#include "glidepath/profile/evaluate_profile.h"

namespace glidepath {

void MoveSampler::Start(const MoveStorage& move, uint32_t axis_count) {
  GLIDEPATH_ASSERT(axis_count >= 1 && axis_count <= kMaxPlanAxes && axis_count == move.curve().axis_count());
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
  const Result<ArcPoint> point = move_->table().Lookup(profile.s, &span_hint_);
  if (!point.ok()) return point.status();

  const Curve& curve = move_->curve();
  GLIDEPATH_TRY(curve.Position(point->piece, point->u, Span<PositionQ32_32>(out->position, axis_count_)));
  CurveSlopeQ40_24 slope[kMaxPlanAxes];
  GLIDEPATH_TRY(curve.Derivative(point->piece, point->u, Span<CurveSlopeQ40_24>(slope, axis_count_)));

  // du per tick = du/ds * ds/dtau / K: Q32 * Q32 = Q64, divided by K, kept as Q62 (so below 2).
  const Int128 du_dtau = MulS64(point->du_ds.raw(), profile.ds_dtau.raw());
  const Int128 du_per_tick = ShiftRightRound(DivRound(du_dtau, k), 2);
  if (!du_per_tick.FitsInt64()) return Status::Overflow();
  const int64_t rate = du_per_tick.ToInt64Unchecked();
  // counts per tick = dC/du (Q24) * du per tick (Q62), to Q32: drop 54 bits.
  for (uint32_t a = 0; a < axis_count_; ++a) {
    const Int128 v = ShiftRightRound(MulS64(slope[a].raw(), rate), 24 + 62 - 32);
    if (!v.FitsInt64()) return Status::Overflow();
    out->velocity[a] = VelocityQ32_32::FromRaw(v.ToInt64Unchecked());
  }
  return Status::Ok();
}

}  // namespace glidepath
