// MoveStorage / MoveBuffer: room for one decoded move, so that RAM does not grow with the plan.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/arclength/arc_table.h"
#include "glidepath/arclength/arc_table_pods.h"
#include "glidepath/base/fixed.h"
#include "glidepath/curve/curve.h"
#include "glidepath/curve/curve_pods.h"
#include "glidepath/plan/plan_format.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath {

class PlanReader;

// One move as the planner stage uses it: its timing, views over its curve and arc-length table
// (whose records live in this storage), its profile, and where its segment runs lie in the blob.
// Filled only by PlanReader, which validates everything first; the capacity-free base of
// MoveBuffer, so that code can take any buffer.
class MoveStorage {
 public:
  MoveStorage(const MoveStorage&) = delete;
  MoveStorage& operator=(const MoveStorage&) = delete;

  uint32_t index() const { return index_; }
  uint32_t ticks() const { return ticks_; }
  uint32_t dwell_ticks() const { return dwell_ticks_; }
  uint32_t trigger_ticks() const { return trigger_ticks_; }
  const Curve& curve() const { return curve_; }
  const ArcTable& table() const { return table_; }
  // The profile's pieces are read where they lie in the blob, so their number costs no RAM.
  ProfileView profile() const { return profile_; }
  uint32_t run_count() const { return run_count_; }
  // kCurve: curve, table and profile as above. kSegments: those are empty, and the motion is
  // segment_count() fitted segments whose knots PlanReader::ReadKnot reads in the blob.
  PlanMoveKind kind() const { return kind_; }
  uint32_t segment_count() const { return segment_count_; }
  // Where the move starts and ends, exactly (C at piece 0, u = 0 and at the last piece, u = 1).
  PositionQ32_32 start(uint32_t axis) const {
    GLIDEPATH_ASSERT(axis < kMaxPlanAxes);
    return start_[axis];
  }
  PositionQ32_32 end(uint32_t axis) const {
    GLIDEPATH_ASSERT(axis < kMaxPlanAxes);
    return end_[axis];
  }

  uint32_t piece_capacity() const { return piece_capacity_; }
  uint32_t span_capacity() const { return static_cast<uint32_t>(span_storage_.size()); }
  uint32_t entry_capacity() const { return static_cast<uint32_t>(entry_storage_.size()); }

 protected:
  MoveStorage(uint32_t piece_capacity, Span<CurveCoeffs> coeffs, Span<ArcTableSpanDesc> spans,
              Span<ArcTableEntry> entries)
      : piece_capacity_(piece_capacity), coeff_storage_(coeffs), span_storage_(spans), entry_storage_(entries) {}
  ~MoveStorage() = default;

 private:
  friend class PlanReader;

  uint32_t piece_capacity_;
  Span<CurveCoeffs> coeff_storage_;
  Span<ArcTableSpanDesc> span_storage_;
  Span<ArcTableEntry> entry_storage_;

  uint32_t index_ = 0;
  uint32_t ticks_ = 0;
  uint32_t dwell_ticks_ = 0;
  uint32_t trigger_ticks_ = 0;
  uint32_t run_count_ = 0;
  size_t runs_offset_ = 0;  // byte offset of the first run in the blob
  PlanMoveKind kind_ = PlanMoveKind::kCurve;
  uint32_t segment_count_ = 0;  // kSegments only
  size_t knots_offset_ = 0;     // kSegments: byte offset of the start knots in the blob
  Curve curve_;
  ArcTable table_;
  ProfileView profile_;
  PositionQ32_32 start_[kMaxPlanAxes];
  PositionQ32_32 end_[kMaxPlanAxes];
};

// Storage for moves of up to MaxPieces curve pieces in up to MaxAxes axes, MaxSpans table spans
// and MaxEntries table entries. Its size is what a firmware spends on plan data, whatever the
// plan's length: 32 * MaxPieces * MaxAxes + 40 * MaxSpans + 16 * MaxEntries bytes, plus about
// 200 bytes for the views and the move's ends (the profile stays in the blob).
template <uint32_t MaxPieces, uint32_t MaxSpans, uint32_t MaxEntries, uint32_t MaxAxes = kMaxPlanAxes>
class MoveBuffer : public MoveStorage {
  static_assert(MaxPieces >= 1 && MaxPieces <= kMaxCurvePieces, "MaxPieces must be 1..kMaxCurvePieces");
  static_assert(MaxAxes >= 1 && MaxAxes <= kMaxPlanAxes, "MaxAxes must be 1..8");
  static_assert(MaxSpans >= 1, "a table has at least one span");
  static_assert(MaxEntries >= 2, "a table has at least two entries");

 public:
  MoveBuffer()
      : MoveStorage(MaxPieces, Span<CurveCoeffs>(coeffs_, MaxPieces * MaxAxes),
                    Span<ArcTableSpanDesc>(spans_, MaxSpans), Span<ArcTableEntry>(entries_, MaxEntries)) {}

 private:
  // Left uninitialized on purpose: PlanReader writes every record before anything reads it, and
  // a host-sized buffer is megabytes that need not be touched.
  CurveCoeffs coeffs_[MaxPieces * MaxAxes];
  ArcTableSpanDesc spans_[MaxSpans];
  ArcTableEntry entries_[MaxEntries];
};

}  // namespace glidepath
