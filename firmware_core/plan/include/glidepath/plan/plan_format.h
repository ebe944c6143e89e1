// The plan.bin format, version 1: the byte layout the host writes and the core reads.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath {

// All integers little-endian, no padding, no alignment assumed. Layout:
//
//   header (kPlanHeaderBytes)
//     0  magic "GPLN"              4  u16 version (1)         6  u16 header bytes (48)
//     8  u32 total bytes (all, CRC included)                  12 u32 tick rate, Hz (1 .. 10^6)
//     16 u32 move count (>= 1)     20 u8 axis count (1..8)    21 u8 0     22 u16 0
//     24 u64 total ticks = 1 + sum over moves of (ticks + dwell ticks), at most 2^31 - 1
//     32 u32 most curve pieces in one move   36 u32 most table spans   40 u32 most table entries
//     44 u32 0
//   axis records (kPlanAxisBytes each, axis count of them)
//     i32 min counts, i32 max counts (min <= max; INT32_MIN/INT32_MAX when unlimited),
//     i64 v_max (VelocityQ32_32 raw, counts per tick; 0 when unlimited),
//     i64 a_max (AccelQ32_32 raw, counts per tick^2; 0 when unlimited)
//   move records, one after the other
//     0  u32 record bytes (this header and everything up to the next record)
//     4  u32 ticks K (>= 1)         8  u32 dwell ticks D        12 u32 trigger pulse ticks (<= D)
//     16 u32 curve pieces P        20 u32 table spans S        24 u32 table entries E
//     28 u32 segment runs R        32 u8 profile type          33 u8 move kind (0: curve)
//     34 u16 profile pieces F      36 u32 0
//     then P * axis count curve records (CurveCoeffs: i64 a, b, c, d; piece-major),
//     S span records (ArcTableSpanDesc: u32 piece, first entry, intervals; i32 s begin, s end;
//     u32 0; u64 index scale, interval width), E entry records (ArcTableEntry: i32 u, u32 0,
//     i64 du/ds), F profile pieces (ProfilePiece: i32 tau start, u8 shape, 3 x u8 0,
//     i64 inverse width, 4 x i64 coefficients), R runs (u32 segment ticks, u32 repeat count):
//     the move's ticks cut into Hermite segments, sum of ticks x count = K.
//   a move whose kind byte (33) is 1 ("segments", kPlanMoveKindSegments) carries its motion as
//   fitted time segments instead of a curve and a profile (a shaped program):
//     0  u32 record bytes          4  u32 ticks K (>= 1)      8  u32 dwell ticks D
//     12 u32 trigger ticks (<= D)  16 u32 segments N (>= 1)   20 u32 0     24 u32 0
//     28 u32 segment runs R (>= 1) 32 u8 0    33 u8 1         34 u16 0     36 u32 0
//     then R runs (as above: sum of ticks x count = K, sum of counts = N), then the start knot
//     of every axis, then N x axis count knots (segment-major: segment i's end, axis by axis).
//     A knot (kPlanKnotBytes) is i64 position (PositionQ32_32 raw counts, |raw| < kMaxPositionRaw)
//     and i64 velocity (VelocityQ32_32 raw counts per tick, |raw| < kMaxStepRaw): segment i of
//     axis a is AxisCubic::FromHermite from the previous segment's exact end (the start knot's
//     position for i = 0) with the previous knot's velocity to knot i, over its run's ticks.
//     The move starts at its start knots' positions and ends at its last knots' positions.
//   u32 CRC-32 of every byte before it.
//
// On a link (UART, USB, SD card) the same bytes travel in checked chunks, each with its own
// header and CRC-32: the chunk framing is in plan_source.h (`glidepath chunk` writes it).
//
// Consistency the reader enforces beyond each record's own checks: each move's curve is
// continuous (every piece ends exactly where the next starts); every move (either kind) starts
// exactly where the move before it ends; the totals and maxima in the header match the moves (a
// segments move counts as 0 pieces, spans and entries).

inline constexpr uint8_t kPlanMagic[4] = {'G', 'P', 'L', 'N'};
inline constexpr uint16_t kPlanVersion = 1;

inline constexpr size_t kPlanHeaderBytes = 48;
inline constexpr size_t kPlanAxisBytes = 24;
inline constexpr size_t kPlanMoveHeaderBytes = 40;
inline constexpr size_t kPlanCurveRecordBytes = 32;
inline constexpr size_t kPlanSpanRecordBytes = 40;
inline constexpr size_t kPlanEntryRecordBytes = 16;
inline constexpr size_t kPlanProfilePieceBytes = kProfilePieceRecordBytes;
inline constexpr size_t kPlanRunBytes = 8;
inline constexpr size_t kPlanKnotBytes = 16;
inline constexpr size_t kPlanChecksumBytes = 4;

// The move kinds (byte 33 of a move record).
enum class PlanMoveKind : uint8_t { kCurve = 0, kSegments = 1 };
inline constexpr uint8_t kPlanMoveKindSegments = static_cast<uint8_t>(PlanMoveKind::kSegments);

// The most axes a plan can carry.
inline constexpr uint32_t kMaxPlanAxes = 8;
// The planner's limits, which the reader applies too: the tick rate, and the program's ticks after
// tick 0 in all (the header's total is 1 + every move's ticks and dwell, at most kMaxPlanTicks + 1,
// so that every tick's index fits an int32) and each move's ticks and dwell alone.
inline constexpr uint32_t kMaxPlanTickHz = 1000000;
inline constexpr uint64_t kMaxPlanTicks = (uint64_t{1} << 31) - 1;

// The header's fields, decoded.
struct PlanHeader {
  uint32_t total_bytes = 0;
  uint32_t tick_hz = 0;
  uint32_t move_count = 0;
  uint32_t axis_count = 0;
  uint64_t total_ticks = 0;
  uint32_t max_pieces = 0;
  uint32_t max_spans = 0;
  uint32_t max_entries = 0;
};

// One axis's limits, in counts and ticks. Unlimited: the INT32 extremes and zero rates.
struct PlanAxis {
  int32_t min_counts = INT32_MIN;
  int32_t max_counts = INT32_MAX;
  VelocityQ32_32 v_max;
  AccelQ32_32 a_max;
};

// One knot of a segments move: where a segment ends, and its velocity there.
struct PlanKnot {
  PositionQ32_32 position;  // counts
  VelocityQ32_32 velocity;  // counts per tick
};

// One run of equal segments.
struct PlanRun {
  uint32_t segment_ticks = 0;
  uint32_t count = 0;
};

}  // namespace glidepath
