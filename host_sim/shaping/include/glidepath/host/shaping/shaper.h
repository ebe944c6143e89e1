// Input shapers: the impulse sequences that cancel (or bound) the residual vibration of one mode.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace glidepath::host {

// The shapers of the input-shaping literature: ZV, ZVD and MZV (Singer & Seering 1990; MZV with
// impulses 3/8 of a damped period apart), the extra-insensitive EI and its two- and three-hump
// forms (Singhose), whose amplitudes and times are the published curve fits in the damping ratio.
enum class ShaperType { kZv, kMzv, kZvd, kEi, kTwoHumpEi, kThreeHumpEi };

inline constexpr ShaperType kShaperTypes[] = {ShaperType::kZv, ShaperType::kMzv, ShaperType::kZvd,
                                              ShaperType::kEi, ShaperType::kTwoHumpEi, ShaperType::kThreeHumpEi};

// The residual vibration the EI family is designed to allow at its humps (5 %).
inline constexpr double kEiVibrationTolerance = 0.05;
inline constexpr double kDefaultShaperDampingRatio = 0.1;
// The longest a shaper may delay a program's end (T_n), in seconds: a scenario's bound.
inline constexpr double kMaxShaperDurationS = 3600;

// The scenario's name ("zv", "mzv", "zvd", "ei", "2hump_ei", "3hump_ei") and back.
const char* ShaperTypeName(ShaperType type);
std::optional<ShaperType> ShaperTypeFromName(const std::string& name);
// "zv, mzv, ..." for messages.
std::string ShaperTypeList();

// A shaper as a scenario gives it: the mode it is tuned to.
struct ShaperSpec {
  ShaperType type = ShaperType::kZv;
  double freq_hz = 0;                                  // > 0, the mode's natural frequency
  double damping_ratio = kDefaultShaperDampingRatio;   // in [0, 1)
};

// Impulses A_i at times T_i (seconds, T_0 = 0, ascending). The amplitudes are as the literature
// writes them (ZV's are 1 and K); the shaped signal divides by their sum.
struct Shaper {
  std::vector<double> amplitudes;
  std::vector<double> times_s;

  double AmplitudeSum() const;
  // T_n: how much later a shaped motion comes to rest.
  double duration_s() const { return times_s.back(); }
};

// The impulses of `spec`. Requires freq_hz > 0 and 0 <= damping_ratio < 1 (std::invalid_argument).
Shaper MakeShaper(const ShaperSpec& spec);

// The residual vibration of a mode of natural frequency freq_hz and damping ratio damping_ratio
// after the shaper's last impulse, as a fraction of what one unit impulse leaves:
// exp(-zeta w T_n) |sum A_i exp(zeta w T_i) exp(j w_d T_i)| / sum A_i, w = 2 pi f, w_d = w sqrt(1 - zeta^2).
double ResidualVibration(const Shaper& shaper, double freq_hz, double damping_ratio);

}  // namespace glidepath::host
