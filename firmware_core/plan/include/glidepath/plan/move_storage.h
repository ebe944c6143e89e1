// MoveStorage: one move's views over its records in the blob, so that RAM does not grow with the
// plan.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/arclength/arc_table.h"
#include "glidepath/base/fixed.h"
#include "glidepath/curve/curve.h"
#include "glidepath/plan/plan_format.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath {

class PlanReader;

// One move as the planner stage uses it: its timing, views over its curve, arc-length table and
// profile, and where its segment runs lie in the blob. Every record stays in the blob (flash, any
// alignment) and is read where it lies, so this is all the RAM a move takes, whatever its size
// (about 200 bytes: the views, and the move's start and end per axis). Filled only by
// PlanReader, which validates everything first.
class MoveStorage {
 public:
  MoveStorage() = default;
  MoveStorage(const MoveStorage&) = delete;
  MoveStorage& operator=(const MoveStorage&) = delete;

  uint32_t index() const { return index_; }
  uint32_t ticks() const { return ticks_; }
  uint32_t dwell_ticks() const { return dwell_ticks_; }
  uint32_t trigger_ticks() const { return trigger_ticks_; }
  const Curve& curve() const { return curve_; }
  const ArcTable& table() const { return table_; }
  ProfileView profile() const { return profile_; }
  uint32_t run_count() const { return run_count_; }
  // kCurve: curve, table and profile as above. kSegments: those are empty, and the motion is
  // segment_count() fitted segments whose knots PlanReader::ReadKnot reads in the blob.
  PlanMoveKind kind() const { return kind_; }
  uint32_t segment_count() const { return segment_count_; }
  // Where the move starts and ends on an axis of the plan's, exactly (C at piece 0, u = 0 and at
  // the last piece, u = 1; a segments move's start and last knots), read in the records.
  PositionQ32_32 start(uint32_t axis) const { return Endpoint(axis, 0); }
  PositionQ32_32 end(uint32_t axis) const { return Endpoint(axis, 1); }

 private:
  friend class PlanReader;

  PositionQ32_32 Endpoint(uint32_t axis, uint32_t at_end) const;
  // A segments move's knot records, in the blob: they follow its runs.
  const uint8_t* knots() const { return runs_ + size_t{run_count_} * kPlanRunBytes; }

  uint32_t index_ = 0;
  uint32_t ticks_ = 0;
  uint32_t dwell_ticks_ = 0;
  uint32_t trigger_ticks_ = 0;
  uint32_t run_count_ = 0;
  const uint8_t* runs_ = nullptr;  // the first run, in the blob (a segments move's knots follow)
  PlanMoveKind kind_ = PlanMoveKind::kCurve;
  uint8_t axis_count_ = 0;
  uint32_t segment_count_ = 0;  // kSegments only
  Curve curve_;
  ArcTable table_;
  ProfileView profile_;
};

}  // namespace glidepath
