// QuarterSine: an odd degree-11 polynomial, Horner in x^2, every product rounded to Q24.40.
#include "glidepath/profile/quarter_sine.h"

#include "mul_shift.h"

namespace glidepath {

namespace {

// Coefficients of x, x^3, ..., x^11 in Q24.40 (their sum is exactly 2^40, so S(1) = 1). The
// fit minimizes the largest |S(x) - sin(pi x / 2)| on [0, 1] subject to S(1) = 1, S'(1) = 0.
constexpr int64_t kCoeff[6] = {1727108825938, -710245027487, 87622901310,
                               -5147433744,   176096582,     -3734823};

constexpr int64_t kOneQ32 = int64_t{1} << 32;

// Every operand of a product here is below 2^42, so each rounded result fits.
using profile_detail::MulShift;

}  // namespace

CoeffQ24_40 QuarterSine(LocalQ32_32 x) {
  int64_t v = x.raw();
  if (v < 0) v = 0;
  if (v > kOneQ32) v = kOneQ32;
  // x^2 kept in Q40: rounding it to Q32 would cost 2^-33, twice the fit's own error.
  const int64_t z = MulShift(v, v, 24);
  int64_t acc = kCoeff[5];
  for (int i = 4; i >= 0; --i) acc = MulShift(acc, z, 40) + kCoeff[i];
  return CoeffQ24_40::FromRaw(MulShift(acc, v, 32));
}

}  // namespace glidepath
