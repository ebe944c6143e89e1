// The shapers' impulses, from the closed forms (ZV, MZV, ZVD) and the published EI curve fits.
#include "glidepath/host/shaping/shaper.h"

#include <cmath>
#include <stdexcept>

namespace glidepath::host {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The damped period of the mode, 1 / (f sqrt(1 - zeta^2)), and the decay over half of it.
struct DampedMode {
  double period_s;
  double half_period_decay;  // exp(-zeta pi / sqrt(1 - zeta^2))
};

DampedMode ModeOf(const ShaperSpec& spec) {
  const double root = std::sqrt(1.0 - spec.damping_ratio * spec.damping_ratio);
  return {1.0 / (spec.freq_hz * root), std::exp(-spec.damping_ratio * kPi / root)};
}

// EI for tolerance V: Singhose's quadratic fits in zeta for the outer amplitudes and cubic for
// the middle impulse's time (as a fraction of the damped period); the middle amplitude closes
// the sum to 1.
Shaper ExtraInsensitive(const ShaperSpec& spec) {
  const double v = kEiVibrationTolerance;
  const double z = spec.damping_ratio;
  const double first = (0.24968 + 0.24961 * v) + ((0.80008 + 1.23328 * v) + (0.49599 + 3.17316 * v) * z) * z;
  const double last = (0.25149 + 0.21474 * v) + ((-0.83249 + 1.41498 * v) + (0.85181 - 4.90094 * v) * z) * z;
  const double middle_time = 0.4999 + (0.46159 + 8.57843 * v) * v * z +
                             (4.26169 - 108.644 * v) * v * z * z + (1.75601 + 336.989 * v) * v * z * z * z;
  const double period = ModeOf(spec).period_s;
  return {{first, 1.0 - first - last, last}, {0.0, middle_time * period, period}};
}

// The multi-hump EI shapers (V = 5 %) as cubic fits in zeta: per impulse, the time in undamped
// periods and the amplitude, each c0 + c1 z + c2 z^2 + c3 z^3.
struct CubicFit {
  double c[4];
  double At(double z) const { return c[0] + z * (c[1] + z * (c[2] + z * c[3])); }
};

Shaper FromFits(const ShaperSpec& spec, const CubicFit* times, const CubicFit* amplitudes, int count) {
  Shaper shaper;
  for (int i = 0; i < count; ++i) {
    shaper.times_s.push_back(times[i].At(spec.damping_ratio) / spec.freq_hz);
    shaper.amplitudes.push_back(amplitudes[i].At(spec.damping_ratio));
  }
  return shaper;
}

constexpr CubicFit kTwoHumpTimes[] = {{{0, 0, 0, 0}},
                                      {{0.49890, 0.16270, -0.54262, 6.16180}},
                                      {{0.99748, 0.18382, -1.58270, 8.17120}},
                                      {{1.49920, -0.09297, -0.28338, 1.85710}}};
constexpr CubicFit kTwoHumpAmplitudes[] = {{{0.16054, 0.76699, 2.26560, -1.22750}},
                                           {{0.33911, 0.45081, -2.58080, 1.73650}},
                                           {{0.34089, -0.61533, -0.68765, 0.42261}},
                                           {{0.15997, -0.60246, 1.00280, -0.93145}}};
constexpr CubicFit kThreeHumpTimes[] = {{{0, 0, 0, 0}},
                                        {{0.49974, 0.23834, 0.44559, 12.4720}},
                                        {{0.99849, 0.29808, -2.36460, 23.3990}},
                                        {{1.49870, 0.10306, -2.01390, 17.0320}},
                                        {{1.99960, -0.28231, 0.61536, 5.40450}}};
constexpr CubicFit kThreeHumpAmplitudes[] = {{{0.11275, 0.76632, 3.29160, -1.44380}},
                                             {{0.23698, 0.61164, -2.57850, 4.85220}},
                                             {{0.30008, -0.19062, -2.14560, 0.13744}},
                                             {{0.23775, -0.73297, 0.46885, -2.08650}},
                                             {{0.11244, -0.45439, 0.96382, -1.46000}}};

}  // namespace

const char* ShaperTypeName(ShaperType type) {
  switch (type) {
    case ShaperType::kZv: return "zv";
    case ShaperType::kMzv: return "mzv";
    case ShaperType::kZvd: return "zvd";
    case ShaperType::kEi: return "ei";
    case ShaperType::kTwoHumpEi: return "2hump_ei";
    case ShaperType::kThreeHumpEi: return "3hump_ei";
  }
  return "?";
}

std::optional<ShaperType> ShaperTypeFromName(const std::string& name) {
  for (const ShaperType type : kShaperTypes) {
    if (name == ShaperTypeName(type)) return type;
  }
  return std::nullopt;
}

std::string ShaperTypeList() {
  std::string list;
  for (const ShaperType type : kShaperTypes) {
    if (!list.empty()) list += ", ";
    list += ShaperTypeName(type);
  }
  return list;
}

double Shaper::AmplitudeSum() const {
  double sum = 0;
  for (const double a : amplitudes) sum += a;
  return sum;
}

Shaper MakeShaper(const ShaperSpec& spec) {
  if (!(spec.freq_hz > 0) || !std::isfinite(spec.freq_hz)) throw std::invalid_argument("shaper: freq_hz must be > 0");
  if (!(spec.damping_ratio >= 0 && spec.damping_ratio < 1)) {
    throw std::invalid_argument("shaper: damping_ratio must be in [0, 1)");
  }
  const DampedMode mode = ModeOf(spec);
  const double k = mode.half_period_decay;
  const double t = mode.period_s;
  switch (spec.type) {
    case ShaperType::kZv: return {{1.0, k}, {0.0, 0.5 * t}};
    case ShaperType::kZvd: return {{1.0, 2.0 * k, k * k}, {0.0, 0.5 * t, t}};
    case ShaperType::kMzv: {
      // Impulses 135 degrees of the damped mode apart; the decay over 3/8 of a period is k^(3/4).
      const double k38 = std::pow(k, 0.75);
      const double outer = 1.0 - 1.0 / std::sqrt(2.0);
      return {{outer, (std::sqrt(2.0) - 1.0) * k38, outer * k38 * k38}, {0.0, 0.375 * t, 0.75 * t}};
    }
    case ShaperType::kEi: return ExtraInsensitive(spec);
    case ShaperType::kTwoHumpEi: return FromFits(spec, kTwoHumpTimes, kTwoHumpAmplitudes, 4);
    case ShaperType::kThreeHumpEi: return FromFits(spec, kThreeHumpTimes, kThreeHumpAmplitudes, 5);
  }
  throw std::invalid_argument("shaper: unknown type");
}

double ResidualVibration(const Shaper& shaper, double freq_hz, double damping_ratio) {
  const double w = 2.0 * kPi * freq_hz;
  const double wd = w * std::sqrt(1.0 - damping_ratio * damping_ratio);
  const double end = shaper.duration_s();
  double in_phase = 0, quadrature = 0;
  for (std::size_t i = 0; i < shaper.amplitudes.size(); ++i) {
    const double t = shaper.times_s[i];
    // exp(zeta w (T_i - T_n)): the decay still ahead of impulse i at the last impulse.
    const double weight = shaper.amplitudes[i] * std::exp(damping_ratio * w * (t - end));
    in_phase += weight * std::cos(wd * t);
    quadrature += weight * std::sin(wd * t);
  }
  return std::hypot(in_phase, quadrature) / shaper.AmplitudeSum();
}

}  // namespace glidepath::host
