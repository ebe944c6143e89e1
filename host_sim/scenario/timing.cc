// The timing rule, with its range checks.
#include "glidepath/host/scenario/timing.h"

#include <algorithm>
#include <cmath>

#include "glidepath/common/input_error.h"

namespace glidepath::host {

namespace {
uint32_t CheckedTicks(double ticks, const std::string& file, const std::string& pointer) {
  if (!(ticks <= static_cast<double>(kMaxTicksPerPart))) {
    throw InputError(file, pointer, "lasts more than " + std::to_string(kMaxTicksPerPart) + " ticks");
  }
  return static_cast<uint32_t>(ticks);
}
}  // namespace

uint32_t MoveTicks(double duration_s, uint32_t tick_hz, DurationKind kind, const std::string& file,
                   const std::string& pointer) {
  if (!std::isfinite(duration_s) || !(duration_s > 0)) {
    throw InputError(file, pointer, "a move's duration must be finite and greater than 0 s");
  }
  const double exact = duration_s * tick_hz;
  const double ticks = kind == DurationKind::kComputed ? std::ceil(exact) : std::round(exact);
  return CheckedTicks(std::max(1.0, ticks), file, pointer);
}

uint32_t DwellTicks(double dwell_s, uint32_t tick_hz, const std::string& file, const std::string& pointer) {
  return CheckedTicks(std::round(dwell_s * tick_hz), file, pointer);
}

uint32_t PulseTicks(double pulse_s, uint32_t tick_hz, const std::string& file, const std::string& pointer) {
  if (pulse_s == 0) return 0;
  return CheckedTicks(std::max(1.0, std::round(pulse_s * tick_hz)), file, pointer);
}

}  // namespace glidepath::host
