// ServoPlant: fixed-step RK4 of the limited second-order loop, and the error it predicts.
#include "glidepath/host/fakes/servo_plant.h"

#include <algorithm>
#include <cmath>

#include "glidepath/base/assert.h"

namespace glidepath::host {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxWnH = 0.1;  // RK4's error per step is about (wn h)^5 / 120: far below a count
}  // namespace

ServoPlant::ServoPlant(const ServoSettings& settings, uint32_t tick_hz) : settings_(settings) {
  GLIDEPATH_ASSERT(tick_hz > 0);
  GLIDEPATH_ASSERT(settings.natural_hz > 0 && settings.damping > 0);
  GLIDEPATH_ASSERT(settings.velocity_limit > 0 && settings.acceleration_limit > 0);
  GLIDEPATH_ASSERT(ServoIntegrable(settings, tick_hz));
  tick_s_ = 1.0 / static_cast<double>(tick_hz);
  wn_ = 2.0 * kPi * settings.natural_hz;
  substeps_ = std::max(1, static_cast<int>(std::ceil(ServoFastestRate(settings) * tick_s_ / kMaxWnH)));
  h_ = tick_s_ / substeps_;
}

double ServoFastestRate(const ServoSettings& settings) {
  const double wn = 2.0 * kPi * settings.natural_hz;
  const double zeta = settings.damping;
  return zeta <= 1.0 ? wn : wn * (zeta + std::sqrt(zeta * zeta - 1.0));
}

bool ServoIntegrable(const ServoSettings& settings, uint32_t tick_hz, double* max_natural_hz) {
  const double max_rate = kMaxServoSubsteps * kMaxWnH * static_cast<double>(tick_hz);
  const double rate = ServoFastestRate(settings);
  if (max_natural_hz != nullptr) *max_natural_hz = settings.natural_hz * (max_rate / rate);
  return std::isfinite(rate) && rate <= max_rate;
}

void ServoPlant::Reset(double position) {
  x_ = position;
  v_ = 0.0;
  a_ = 0.0;
}

double ServoPlant::Acceleration(double x, double v, double r, double rv, bool* saturated) const {
  double a = wn_ * wn_ * (r - x) + 2.0 * settings_.damping * wn_ * (rv - v);
  const double a_lim = settings_.acceleration_limit;
  if (a > a_lim || a < -a_lim) {
    a = a > 0 ? a_lim : -a_lim;
    *saturated = true;
  }
  // At the velocity limit the drive does not push further out.
  const double v_lim = settings_.velocity_limit;
  if ((v >= v_lim && a > 0) || (v <= -v_lim && a < 0)) {
    a = 0.0;
    *saturated = true;
  }
  return a;
}

void ServoPlant::AdvanceTick(double reference, double reference_velocity) {
  const double v_start = v_;
  bool saturated = false;
  double t = 0.0;
  for (int i = 0; i < substeps_; ++i) {
    const double half = 0.5 * h_;
    const double r0 = reference + reference_velocity * t;
    const double rm = reference + reference_velocity * (t + half);
    const double r1 = reference + reference_velocity * (t + h_);
    const double k1x = v_;
    const double k1v = Acceleration(x_, v_, r0, reference_velocity, &saturated);
    const double k2x = v_ + half * k1v;
    const double k2v = Acceleration(x_ + half * k1x, k2x, rm, reference_velocity, &saturated);
    const double k3x = v_ + half * k2v;
    const double k3v = Acceleration(x_ + half * k2x, k3x, rm, reference_velocity, &saturated);
    const double k4x = v_ + h_ * k3v;
    const double k4v = Acceleration(x_ + h_ * k3x, k4x, r1, reference_velocity, &saturated);
    x_ += h_ / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    v_ += h_ / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    v_ = std::clamp(v_, -settings_.velocity_limit, settings_.velocity_limit);
    t = (i + 1) * h_;
  }
  a_ = (v_ - v_start) / tick_s_;
  if (saturated) ++saturated_ticks_;
}

double PredictedMaxFollowingError(const ServoSettings& settings, uint32_t tick_hz,
                                  double peak_acceleration) {
  const double wn = 2.0 * kPi * settings.natural_hz;
  const double zeta = settings.damping;
  const double q = zeta < 1.0 ? std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta)) : 0.0;
  const double g1 = zeta < 1.0 ? 1.0 / (zeta * wn * std::sqrt(1.0 - zeta * zeta)) : 2.0 * zeta / wn;
  const double dt = 1.0 / static_cast<double>(tick_hz);
  const double h1 = (1.0 + q) / ((1.0 - q) * wn * wn);
  const double total_variation = (1.0 + q) / (1.0 - q);
  const double a = std::fabs(peak_acceleration);
  return a * h1 + 0.5 * a * dt * (g1 + dt) + 0.25 * a * dt * dt * (1.0 + total_variation) +
         0.5 * (1.0 + total_variation);
}

double SteadyFollowingError(const ServoSettings& settings, double acceleration) {
  const double wn = 2.0 * kPi * settings.natural_hz;
  return acceleration / (wn * wn);
}

}  // namespace glidepath::host
