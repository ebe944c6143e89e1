// Curve: Horner's rule in Q40.24 with 128-bit products, so that a valid piece never overflows.
#include "glidepath/curve/curve.h"

#include "glidepath/base/wide.h"

namespace glidepath {

namespace {

// (p * u) / 2^30 rounded by the project's rule, plus q, for u in [0, 2^30]; |p|, |q| <= 2^61 by
// the coefficient bound, so the sum fits. Exact in 64 bits: with p = hi 2^32 + lo (hi = floor(p /
// 2^32), lo the low 32 bits), p u = 4 hi u 2^30 + lo u, where 4 hi u is in [-2^63, 2^63 - 2^32]
// and 0 <= lo u < 2^62 (for any int64 p: the rounded product always fits). Rounding to nearest with
// ties away from zero is floor((x + h) / 2^30) for x = p u >= 0 and floor((x + h - 1) / 2^30) for x
// < 0 (h = 2^29), and the integer part 4 hi u leaves the floor unchanged, so only lo u + h (- 1) is
// divided, in 64 bits.
int64_t MulAddU(int64_t p, int32_t u_raw, int64_t q) {
  const int64_t u = u_raw;
  const int64_t hi = p >> 32;  // floor(p / 2^32): |hi| <= 2^29
  const uint64_t lo = static_cast<uint32_t>(p);
  constexpr uint64_t kHalf = uint64_t{1} << (UnitQ2_30::kFracBits - 1);
  const uint64_t negative = p < 0 && u_raw != 0 ? 1u : 0u;
  const uint64_t low = (lo * static_cast<uint64_t>(u) + kHalf - negative) >> UnitQ2_30::kFracBits;
  return hi * u * 4 + static_cast<int64_t>(low) + q;
}

bool InUnitInterval(UnitQ2_30 u) { return u.raw() >= 0 && u.raw() <= (int32_t{1} << 30); }

}  // namespace

PositionQ32_32 EvaluatePosition(const CurveCoeffs& c, UnitQ2_30 u) {
  GLIDEPATH_ASSERT(InUnitInterval(u));
  const int32_t x = u.raw();
  const int64_t q24 = MulAddU(MulAddU(MulAddU(c.a, x, c.b), x, c.c), x, c.d);
  // The control hull lies within the int32 count range (Validate), so the shift cannot overflow.
  constexpr int kShift = PositionQ32_32::kFracBits - CurveCoeffQ40_24::kFracBits;
  constexpr int64_t kLimit = INT64_MAX >> kShift;
  GLIDEPATH_ASSERT(q24 <= kLimit && q24 >= -kLimit);
  return PositionQ32_32::FromRaw(q24 * (int64_t{1} << kShift));
}

CurveSlopeQ40_24 EvaluateDerivative(const CurveCoeffs& c, UnitQ2_30 u) {
  GLIDEPATH_ASSERT(InUnitInterval(u));
  const int32_t x = u.raw();
  return CurveSlopeQ40_24::FromRaw(MulAddU(MulAddU(3 * c.a, x, 2 * c.b), x, c.c));
}

Result<Curve> Curve::Create(CurveDesc desc, Span<const CurveCoeffs> coeffs) {
  GLIDEPATH_TRY(desc.Validate());
  if (coeffs.size() != static_cast<size_t>(desc.piece_count) * desc.axis_count)
    return Status::CorruptData();
  for (const CurveCoeffs& c : coeffs) GLIDEPATH_TRY(c.Validate());
  Curve curve;
  curve.desc_ = desc;
  curve.coeffs_ = coeffs;
  return curve;
}

Status Curve::OverRecords(CurveDesc desc, const uint8_t* records, Curve* out) {
  GLIDEPATH_TRY(desc.Validate());
  const size_t count = static_cast<size_t>(desc.piece_count) * desc.axis_count;
  for (size_t i = 0; i < count; ++i)
    GLIDEPATH_TRY(DecodeCurveRecord(records + i * kCurveRecordBytes).Validate());
  out->desc_ = desc;
  out->coeffs_ = Span<const CurveCoeffs>();
  out->records_ = records;
  return Status::Ok();
}

Status Curve::CheckArguments(uint32_t piece, UnitQ2_30 u, size_t out_size) const {
  if (piece >= desc_.piece_count) return Status::OutOfRange();
  if (!InUnitInterval(u) || out_size < desc_.axis_count) return Status::InvalidArgument();
  return Status::Ok();
}

Status Curve::Position(uint32_t piece, UnitQ2_30 u, Span<PositionQ32_32> out) const {
  GLIDEPATH_TRY(CheckArguments(piece, u, out.size()));
  for (uint32_t axis = 0; axis < desc_.axis_count; ++axis)
    out[axis] = EvaluatePosition(coeffs(piece, axis), u);
  return Status::Ok();
}

Status Curve::Derivative(uint32_t piece, UnitQ2_30 u, Span<CurveSlopeQ40_24> out) const {
  GLIDEPATH_TRY(CheckArguments(piece, u, out.size()));
  for (uint32_t axis = 0; axis < desc_.axis_count; ++axis)
    out[axis] = EvaluateDerivative(coeffs(piece, axis), u);
  return Status::Ok();
}

}  // namespace glidepath
