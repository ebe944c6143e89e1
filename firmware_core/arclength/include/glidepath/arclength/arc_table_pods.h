// The plan's records of a move's compact arc-length table: spans of entries uniform in arc length.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/byte_reader.h"
#include "glidepath/base/fixed.h"
#include "glidepath/base/status.h"

namespace glidepath {

// The table maps the normalized arc length s in [0, 1] (the fraction of the move's length, as
// UnitQ2_30) to a curve piece and its parameter u (UnitQ2_30), with du/ds (RateQ32_32).
//
// Why spans: inside a piece, away from points where C'(u) = 0, u(s) is smooth; but at a junction
// of two pieces du/ds jumps (their parametric speeds differ, and at a corner their directions
// too), and where the speed is zero du/ds is infinite (u - u* grows like the square root of
// s - s*). A cubic Hermite interpolant is accurate only where u(s) is smooth, so the table is cut
// into spans at every piece junction and at every interior minimum of the speed; the host builder
// halves a span further wherever one uniform spacing cannot meet the tolerance (towards a
// zero-speed end the spans shrink geometrically). Inside a span the entries are uniform in s, so
// the entry is found by one multiplication (index_scale), never a search; the span is found by a
// binary search over the few spans, or in O(1) from the previous span while s only grows.
//
// Why u as UnitQ2_30: 1.0 is exact, it is the format every stage hands u in, and its resolution
// 2^-30 moves a point by |C'(u)| * 2^-31 counts at most: under 1/256 count unless a piece's
// parametric speed exceeds 2^23 counts per unit u (e.g. one piece of 100 m at 80 counts/mm). The
// builder verifies the table against this and every other rounding, on dense samples.

inline constexpr int32_t kUnitOneRaw = int32_t{1} << 30;  // 1.0 in UnitQ2_30
// The most intervals one span may hold.
inline constexpr uint32_t kMaxArcIntervalsPerSpan = uint32_t{1} << 16;

// One entry: the piece parameter at an entry's s, and du/ds there. The cubic Hermite interpolant
// of an interval uses its two end entries: their u and their slopes times the interval's width.
struct ArcTableEntry {
  int32_t u;          // UnitQ2_30 raw, 0 .. 2^30
  uint32_t reserved;  // 0 (keeps du_ds 8-byte aligned)
  int64_t du_ds;      // RateQ32_32 raw, 0 .. kMaxDuDsRaw; s is the normalized arc length

  static constexpr int64_t kMaxDuDsRaw = int64_t{1} << 62;  // du/ds <= 2^30

  // Returns: ok; kCorruptData when u is outside [0, 1], du_ds outside [0, kMaxDuDsRaw] or
  // reserved is not 0.
  Status Validate() const;
};
static_assert(sizeof(ArcTableEntry) == 16, "ArcTableEntry is a 16-byte plan record");

// One span: N intervals of equal width in s over [s_begin, s_end], all inside one piece; it owns
// the N + 1 entries first_entry .. first_entry + N (the first and the last at its ends).
struct ArcTableSpanDesc {
  uint32_t piece;           // the curve piece the span lies in
  uint32_t first_entry;     // index of its first entry in the move's entry array
  uint32_t interval_count;  // N, 1 .. min(kMaxArcIntervalsPerSpan, s_end - s_begin)
  int32_t s_begin;          // UnitQ2_30 raw
  int32_t s_end;            // UnitQ2_30 raw, > s_begin
  uint32_t reserved;        // 0
  // round(N * 2^63 / W), W = s_end - s_begin: (s - s_begin) * index_scale / 2^31 is the
  // position of s in intervals, with 32 fraction bits (N <= W keeps it below 2^63).
  uint64_t index_scale;
  // round(W * 2^32 / N): one interval's width in normalized s with 62 fraction bits.
  uint64_t interval_width;

  // Checks the span on its own (the table checks how spans fit together).
  // Returns: ok; kCorruptData when the s range is empty or leaves [0, 1], N is 0 or above
  // min(kMaxArcIntervalsPerSpan, W), first_entry + N overflows, reserved is not 0, or
  // index_scale or interval_width is not the rounded value above.
  Status Validate() const;
};
static_assert(sizeof(ArcTableSpanDesc) == 40, "ArcTableSpanDesc is a 40-byte plan record");

// The records as the plan stores them, little-endian, in the order of the fields above: a span
// in 40 bytes, an entry in 16.
inline constexpr size_t kArcSpanRecordBytes = 40;
inline constexpr size_t kArcEntryRecordBytes = 16;
inline ArcTableSpanDesc DecodeArcSpanRecord(const uint8_t* record) {
  return ArcTableSpanDesc{LoadU32LE(record),      LoadU32LE(record + 4),  LoadU32LE(record + 8),
                          LoadI32LE(record + 12), LoadI32LE(record + 16), LoadU32LE(record + 20),
                          LoadU64LE(record + 24), LoadU64LE(record + 32)};
}
inline ArcTableEntry DecodeArcEntryRecord(const uint8_t* record) {
  return ArcTableEntry{LoadI32LE(record), LoadU32LE(record + 4), LoadI64LE(record + 8)};
}

}  // namespace glidepath
