// The plan's description of a move's curve: per piece and axis, power-basis cubic coefficients.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/byte_reader.h"
#include "glidepath/base/fixed.h"
#include "glidepath/base/status.h"

namespace glidepath {

// The most axes a curve may have (the plan format's limit, the interpolator's default).
inline constexpr uint32_t kMaxCurveAxes = 8;
// The most pieces a move's curve may have; keeps piece * axis indices far from uint32 overflow.
inline constexpr uint32_t kMaxCurvePieces = uint32_t{1} << 24;

// One axis of one cubic piece: C(u) = ((a u + b) u + c) u + d for u in [0, 1], in counts.
// Each field is the raw value of a CurveCoeffQ40_24 (counts with 24 fraction bits).
//
// Why Q40.24: positions are int32 counts (PositionQ32_32), and the power-basis coefficients of a
// Bezier piece reach 8 times its control points' magnitude (a = -P0 + 3 P1 - 3 P2 + P3), so they
// need 34 integer bits plus sign; 24 fraction bits make each coefficient's rounding at most
// 2^-25 count, and Horner's three rounded products add at most 1.5 * 2^-24, together under
// 2^-22 count, far below the 1/256 count the plan may spend here. The magnitude bound below
// (2^35 counts) makes every Horner partial sum fit int64 without checks.
struct CurveCoeffs {
  int64_t a;
  int64_t b;
  int64_t c;
  int64_t d;

  // Largest |coefficient|, raw: 2^35 counts.
  static constexpr int64_t kMaxMagnitudeRaw = int64_t{1} << 59;

  // Checks one axis of one piece.
  // Returns:
  //   ok             every coefficient within +-2^35 counts and the piece's Bezier control
  //                  points (hence, by the convex hull property, the whole piece) within the
  //                  int32 count range, so that a position always fits PositionQ32_32
  //   kCorruptData   otherwise
  Status Validate() const;
};
static_assert(sizeof(CurveCoeffs) == 32, "CurveCoeffs is a 32-byte plan record");

// The shape of a move's coefficient array: piece-major, coeffs[piece * axis_count + axis].
struct CurveDesc {
  uint32_t piece_count;
  uint32_t axis_count;

  // Returns: ok; kCorruptData when axis_count is outside 1..kMaxCurveAxes or piece_count outside
  // 1..kMaxCurvePieces.
  Status Validate() const;
};
static_assert(sizeof(CurveDesc) == 8, "CurveDesc is an 8-byte plan record");

// A CurveCoeffs as the plan stores it: a, b, c, d as little-endian int64, 32 bytes.
inline constexpr size_t kCurveRecordBytes = 32;
inline CurveCoeffs DecodeCurveRecord(const uint8_t* record) {
  return CurveCoeffs{LoadI64LE(record), LoadI64LE(record + 8), LoadI64LE(record + 16),
                     LoadI64LE(record + 24)};
}

}  // namespace glidepath
