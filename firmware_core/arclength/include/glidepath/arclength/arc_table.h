// ArcTable: a view over a move's compact arc-length table; s -> (piece, u, du/ds) and u -> s.
#pragma once

#include <stdint.h>

#include "glidepath/arclength/arc_table_pods.h"
#include "glidepath/base/fixed.h"
#include "glidepath/base/result.h"
#include "glidepath/base/span.h"

namespace glidepath {

// A place on the move's curve found from its normalized arc length.
struct ArcPoint {
  uint32_t piece = 0;
  UnitQ2_30 u;       // the piece's parameter
  RateQ32_32 du_ds;  // the derivative of the interpolated u(s), s normalized (>= 0)
};

// The Hermite arithmetic works on u with this many fraction bits (Q9.54 in int64), so that only
// the final u is rounded to UnitQ2_30.
inline constexpr int kArcHermiteFracBits = 54;

// An entry's slope times an interval's width: the Hermite tangent, in u per interval (Q.54 raw).
// du_ds is a valid entry's raw RateQ32_32 and interval_width a valid span's Q0.62 width.
int64_t ArcIntervalTangent(int64_t du_ds, uint64_t interval_width);

// u(s) inside one span: `entries` are the span's own N + 1 entries, s_raw in [s_begin, s_end]
// (raw UnitQ2_30). The interval is (s - s_begin) * index_scale / 2^63 (an index, no search); inside
// it, the cubic Hermite interpolant of the two end entries' u and tangents. u is rounded once
// and kept between the two entries' u. The span and entries must have passed ValidateArcTable.
// Returns: ok; kOverflow when du/ds does not fit RateQ32_32 (not for tables the host builds).
Result<ArcPoint> InterpolateArcSpan(const ArcTableSpanDesc& span, Span<const ArcTableEntry> entries,
                                    int32_t s_raw);

// Checks a whole table, every record and how the records fit together.
// Returns:
//   ok
//   kCorruptData  no spans; a span or entry fails its Validate; entries.size() differs from the
//                 spans' N + 1 entries each, or first_entry is not their running sum; the spans do
//                 not cover [0, 1] in order without gaps; a piece index is >= piece_count or
//                 decreases; u decreases inside a span; a tangent exceeds 3 times its interval's
//                 rise in u (the Fritsch-Carlson bound: with it every interval is monotone); the
//                 table does not start at u = 0 or end at u = 1; consecutive spans of one piece do
//                 not share their u, or a span leaving a piece does not end at u = 1 and the next
//                 start at u = 0
Status ValidateArcTable(Span<const ArcTableSpanDesc> spans, Span<const ArcTableEntry> entries,
                        uint32_t piece_count);

// The table of one move, either decoded in RAM or the plan's records read where they lie (flash,
// any alignment), decoded one at a time. The view borrows them; they must outlive it.
class ArcTable {
 public:
  constexpr ArcTable() = default;

  // Returns: ok; kCorruptData as ValidateArcTable.
  static Result<ArcTable> Create(Span<const ArcTableSpanDesc> spans,
                                 Span<const ArcTableEntry> entries, uint32_t piece_count);
  // The same over the plan's records: span_count of kArcSpanRecordBytes at span_records and
  // entry_count of kArcEntryRecordBytes at entry_records, all readable (the plan reader has
  // bounds-checked them). *out is set only when the table is valid. A Status and an out-parameter
  // rather than a Result: the core then carries no Result<ArcTable> (0.1 KB of flash).
  // Returns: ok; kCorruptData as ValidateArcTable.
  static Status OverRecords(const uint8_t* span_records, uint32_t span_count,
                            const uint8_t* entry_records, uint32_t entry_count,
                            uint32_t piece_count, ArcTable* out);

  uint32_t span_count() const { return span_count_; }
  uint32_t entry_count() const { return entry_count_; }
  // Span i and entry i (below span_count() and entry_count(), asserted), decoded.
  ArcTableSpanDesc span(uint32_t i) const {
    GLIDEPATH_ASSERT(i < span_count_);
    return span_records_ != nullptr
               ? DecodeArcSpanRecord(span_records_ + size_t{i} * kArcSpanRecordBytes)
               : spans_[i];
  }
  ArcTableEntry entry(uint32_t i) const {
    GLIDEPATH_ASSERT(i < entry_count_);
    return entry_records_ != nullptr
               ? DecodeArcEntryRecord(entry_records_ + size_t{i} * kArcEntryRecordBytes)
               : entries_[i];
  }

  // The piece, u and du/ds at normalized arc length s. The span is found by binary search over
  // the spans; the entry inside it by one multiplication.
  // Returns: ok; kInvalidArgument when s is outside [0, 1]; kOverflow as InterpolateArcSpan.
  Result<ArcPoint> Lookup(UnitQ2_30 s) const;
  // The same, starting from *span_hint (the span of the previous lookup, updated): O(1) while s
  // stays in that span or moves to the next one, as it does when streaming.
  Result<ArcPoint> Lookup(UnitQ2_30 s, uint32_t* span_hint) const;

  // The inverse: the normalized arc length s at which the table reaches (piece, u), found by
  // binary search over spans and entries and bisection of the monotone Hermite interval to
  // 2^-32 of an interval.
  // Returns:
  //   ok
  //   kInvalidArgument  u outside [0, 1]
  //   kOutOfRange       piece >= the table's pieces, or a piece so short the table skips it
  Result<UnitQ2_30> ArcLengthAt(uint32_t piece, UnitQ2_30 u) const;

 private:
  uint32_t FindSpan(int32_t s_raw) const;

  Span<const ArcTableSpanDesc> spans_;  // decoded records, or
  Span<const ArcTableEntry> entries_;
  const uint8_t* span_records_ = nullptr;  // the plan's records
  const uint8_t* entry_records_ = nullptr;
  uint32_t span_count_ = 0;
  uint32_t entry_count_ = 0;
};

}  // namespace glidepath
