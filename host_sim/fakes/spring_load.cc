// SpringLoad: the exact one-tick transition of the mount's mode, and the settle window after a run.
#include "glidepath/host/fakes/spring_load.h"

#include <algorithm>
#include <cmath>

#include "glidepath/base/assert.h"
#include "glidepath/host/fakes/servo_plant.h"

namespace glidepath::host {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxRadiansPerTick = kMaxServoSubsteps * 0.1;  // the servo loop's own ceiling
constexpr int kTaylorTerms =
    18;  // at norm <= 0.5 the remainder is below 0.5^19 / 19!: far below an ulp

using Matrix = double[2][2];

void Multiply(const Matrix a, const Matrix b, Matrix out) {
  Matrix r;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
  }
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) out[i][j] = r[i][j];
  }
}

// exp(m) for a 2x2 matrix: halve m until its norm is at most 0.5, sum the Taylor series, square
// back. Only +, -, * and /, in a fixed order.
void MatrixExponential(const Matrix m, Matrix out) {
  const double norm =
      std::max(std::fabs(m[0][0]) + std::fabs(m[1][0]), std::fabs(m[0][1]) + std::fabs(m[1][1]));
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.5) {
    scale *= 0.5;
    ++squarings;
  }
  Matrix a = {{m[0][0] * scale, m[0][1] * scale}, {m[1][0] * scale, m[1][1] * scale}};
  Matrix term = {{1.0, 0.0}, {0.0, 1.0}};
  Matrix sum = {{1.0, 0.0}, {0.0, 1.0}};
  for (int k = 1; k <= kTaylorTerms; ++k) {
    Multiply(term, a, term);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        term[i][j] /= k;
        sum[i][j] += term[i][j];
      }
    }
  }
  for (int s = 0; s < squarings; ++s) Multiply(sum, sum, sum);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) out[i][j] = sum[i][j];
  }
}

}  // namespace

double MaxResonanceHz(uint32_t tick_hz) {
  return kMaxRadiansPerTick * static_cast<double>(tick_hz) / (2.0 * kPi);
}

uint64_t ResonanceSettleTicks(const ResonanceSettings& settings, uint32_t tick_hz) {
  const double period_s = 1.0 / settings.freq_hz;
  const double w = 2.0 * kPi * settings.freq_hz;
  // ln(20): the envelope at 5 % of where it started.
  const double decay_s =
      settings.damping > 0.0 ? 2.995732273553991 / (settings.damping * w) : 20.0 * period_s;
  const double settle_s =
      std::min({std::clamp(decay_s, 2.0 * period_s, 20.0 * period_s), kMaxResonanceSettleS});
  return static_cast<uint64_t>(std::ceil(settle_s * static_cast<double>(tick_hz)));
}

SpringLoad::SpringLoad(const ResonanceSettings& settings, uint32_t tick_hz) : settings_(settings) {
  GLIDEPATH_ASSERT(tick_hz > 0);
  GLIDEPATH_ASSERT(settings.freq_hz >= kMinResonanceHz &&
                   settings.freq_hz <= MaxResonanceHz(tick_hz));
  GLIDEPATH_ASSERT(settings.damping >= 0.0 && settings.damping < 1.0);
  tick_s_ = 1.0 / static_cast<double>(tick_hz);
  w_ = 2.0 * kPi * settings.freq_hz;
  // d/dt (z, z'/w) = w [[0, 1], [-1, -2 zeta]] (z, z'/w).
  const double wh = w_ * tick_s_;
  const Matrix generator = {{0.0, wh}, {-wh, -2.0 * settings.damping * wh}};
  MatrixExponential(generator, phi_);
}

void SpringLoad::Reset(double position) {
  carriage_ = position;
  carriage_velocity_ = 0.0;
  z_ = 0.0;
  zr_ = 0.0;
}

void SpringLoad::AdvanceTick(double carriage_end) {
  const double velocity = (carriage_end - carriage_) / tick_s_;
  // y' is continuous where the carriage's velocity changes, so z' = y' - x' takes the change.
  zr_ -= (velocity - carriage_velocity_) / w_;
  const double z = phi_[0][0] * z_ + phi_[0][1] * zr_;
  const double zr = phi_[1][0] * z_ + phi_[1][1] * zr_;
  z_ = z;
  zr_ = zr;
  carriage_ = carriage_end;
  carriage_velocity_ = velocity;
}

}  // namespace glidepath::host
