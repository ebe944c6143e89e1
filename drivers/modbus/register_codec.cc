// Register codec: word order and exact integer scaling with the project's rounding rule.
#include "glidepath/drivers/modbus/register_codec.h"

namespace glidepath::drivers {

namespace {

// a / b rounded to nearest, ties away from zero; b > 0; |a| < 2^62, so a + b/2 cannot overflow.
int64_t RoundDiv(int64_t a, int64_t b) {
  return a >= 0 ? (a + b / 2) / b : -((-a + b / 2) / b);
}

std::optional<int32_t> Fit(int64_t v) {
  if (v < INT32_MIN || v > INT32_MAX) return std::nullopt;
  return static_cast<int32_t>(v);
}

}  // namespace

void PutInt32(int32_t value, WordOrder order, uint16_t out[2]) {
  const uint32_t bits = static_cast<uint32_t>(value);
  const uint16_t high = static_cast<uint16_t>(bits >> 16);
  const uint16_t low = static_cast<uint16_t>(bits & 0xFFFFu);
  out[0] = order == WordOrder::kHighFirst ? high : low;
  out[1] = order == WordOrder::kHighFirst ? low : high;
}

int32_t GetInt32(const uint16_t in[2], WordOrder order) {
  const uint32_t high = order == WordOrder::kHighFirst ? in[0] : in[1];
  const uint32_t low = order == WordOrder::kHighFirst ? in[1] : in[0];
  return static_cast<int32_t>(high << 16 | low);
}

// |counts| < 2^31 and |numerator|, denominator <= 10^9 < 2^30, so every product is below 2^61.
std::optional<int32_t> CountsToDrive(int32_t counts, const Scale& scale) {
  return Fit(RoundDiv(int64_t{counts} * scale.numerator, scale.denominator));
}

std::optional<int32_t> DriveToCounts(int32_t drive, const Scale& scale) {
  const int64_t sign = scale.numerator < 0 ? -1 : 1;
  return Fit(RoundDiv(int64_t{drive} * scale.denominator * sign, scale.numerator * sign));
}

}  // namespace glidepath::drivers
