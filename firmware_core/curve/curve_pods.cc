// Validation of the curve records a plan carries.
#include "glidepath/curve/curve_pods.h"

namespace glidepath {

namespace {

// |3 P| of a control point, in raw Q40.24, must stay within 3 * (2^31 - 1) counts.
constexpr bool WithinThreeTimesInt32(int64_t three_p) {
  constexpr int64_t kLimit = 3 * ((int64_t{1} << 31) - 1) * (int64_t{1} << 24);
  return three_p >= -kLimit && three_p <= kLimit;
}

}  // namespace

Status CurveCoeffs::Validate() const {
  const int64_t coefficients[4] = {a, b, c, d};
  for (int64_t v : coefficients) {
    if (v < -kMaxMagnitudeRaw || v > kMaxMagnitudeRaw) return Status::CorruptData();
  }
  // Control points times three, exact in integers: 3 P0 = 3d, 3 P1 = 3d + c, 3 P2 = 3d + 2c + b,
  // 3 P3 = 3 (a + b + c + d). With |coefficient| <= 2^59 none of these leaves int64.
  const int64_t three_p0 = 3 * d;
  const int64_t three_p[4] = {three_p0, three_p0 + c, three_p0 + 2 * c + b, 3 * (a + b + c + d)};
  for (int64_t v : three_p) {
    if (!WithinThreeTimesInt32(v)) return Status::CorruptData();
  }
  return Status::Ok();
}

Status CurveDesc::Validate() const {
  if (axis_count < 1 || axis_count > kMaxCurveAxes) return Status::CorruptData();
  if (piece_count < 1 || piece_count > kMaxCurvePieces) return Status::CorruptData();
  return Status::Ok();
}

}  // namespace glidepath
