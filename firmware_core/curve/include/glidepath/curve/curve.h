// Curve: a view over a move's curve records; a piece's position and dC/du in fixed point.
#pragma once

#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/base/result.h"
#include "glidepath/base/span.h"
#include "glidepath/curve/curve_pods.h"

namespace glidepath {

// C(u) of one axis of a valid piece (CurveCoeffs::Validate ok), u in [0, 1], by Horner's rule
// with every product rounded to Q40.24; within 2^-22 count of the exact polynomial of the
// stored coefficients. At u = 1 it is exactly a + b + c + d.
PositionQ32_32 EvaluatePosition(const CurveCoeffs& coeffs, UnitQ2_30 u);
// dC/du = (3a u + 2b) u + c of one axis of a valid piece, in counts per unit u.
CurveSlopeQ40_24 EvaluateDerivative(const CurveCoeffs& coeffs, UnitQ2_30 u);

// The curve of one move: piece_count pieces of axis_count axes, coefficients piece-major, either
// decoded in RAM or the plan's records read where they lie (flash, any alignment), decoded one
// at a time. The view borrows them; they must outlive it.
class Curve {
 public:
  constexpr Curve() = default;

  // Validates the whole curve once, so that evaluation needs no checks beyond its arguments.
  // Returns:
  //   ok
  //   kCorruptData   desc fails CurveDesc::Validate, coeffs.size() != piece_count * axis_count,
  //                  or a record fails CurveCoeffs::Validate
  static Result<Curve> Create(CurveDesc desc, Span<const CurveCoeffs> coeffs);
  // The same over the plan's records: piece_count * axis_count of kCurveRecordBytes at records,
  // piece-major, all readable (the plan reader has bounds-checked them). *out is set only when
  // the curve is valid; a Status, so that the core carries no Result<Curve> (0.1 KB of flash).
  // Returns: ok; kCorruptData as Create.
  static Status OverRecords(CurveDesc desc, const uint8_t* records, Curve* out);

  uint32_t piece_count() const { return desc_.piece_count; }
  uint32_t axis_count() const { return desc_.axis_count; }
  CurveCoeffs coeffs(uint32_t piece, uint32_t axis) const {
    GLIDEPATH_ASSERT(piece < desc_.piece_count && axis < desc_.axis_count);
    const size_t i = static_cast<size_t>(piece) * desc_.axis_count + axis;
    return records_ != nullptr ? DecodeCurveRecord(records_ + i * kCurveRecordBytes) : coeffs_[i];
  }

  // C(u) of every axis of a piece into out[0 .. axis_count).
  // Returns:
  //   ok
  //   kOutOfRange       piece >= piece_count
  //   kInvalidArgument  u outside [0, 1], or out holds fewer than axis_count values
  Status Position(uint32_t piece, UnitQ2_30 u, Span<PositionQ32_32> out) const;
  // dC/du of every axis of a piece into out[0 .. axis_count); the same codes as Position.
  Status Derivative(uint32_t piece, UnitQ2_30 u, Span<CurveSlopeQ40_24> out) const;

 private:
  Status CheckArguments(uint32_t piece, UnitQ2_30 u, size_t out_size) const;

  CurveDesc desc_{};
  Span<const CurveCoeffs> coeffs_;   // decoded coefficients, or
  const uint8_t* records_ = nullptr;  // the plan's records
};

}  // namespace glidepath
