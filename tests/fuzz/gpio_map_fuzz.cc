// Fuzz target: GPIO map text → ParseMapText → ParseGpioMap. A bad map must end in a InputError that
// keeps its contract; an accepted map must use no line twice and fit the core's axis count;
// anything else, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "glidepath/devices/setpoint.h"
#include "glidepath/drivers/gpio/gpio_map.h"
#include "glidepath/common/input_error.h"
#include "glidepath/drivers/map_node.h"
#include "input_error_contract.h"

namespace {

namespace drivers = glidepath::drivers;
using glidepath::fuzz::Finding;

constexpr const char* kFile = "fuzz_gpio.json";

void CheckMap(const drivers::GpioMap& map) {
  if (map.axes.size() > static_cast<size_t>(glidepath::kDefaultMaxAxes)) Finding("more axes than the core has");
  std::set<std::pair<std::string, unsigned>> used;
  const auto use = [&](const std::optional<drivers::LineMap>& line) {
    if (!line) return;
    if (line->chip.empty()) Finding("a line without a chip at " + line->pointer);
    if (!used.insert({line->chip, line->offset}).second) {
      Finding("line " + std::to_string(line->offset) + " of " + line->chip + " used twice");
    }
  };
  for (const drivers::StepperAxisMap& axis : map.axes) {
    use(axis.step);
    use(axis.direction);
    use(axis.enable);
    use(axis.limit_min);
    use(axis.limit_max);
    use(axis.home);
  }
  use(map.estop);
  use(map.camera_trigger);
  if (map.step_pulse_ns < 0 || map.direction_setup_ns < 0) Finding("negative pulse timing");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    CheckMap(drivers::ParseGpioMap(drivers::ParseMapText(text, kFile), kFile));
  } catch (const glidepath::InputError& error) {
    glidepath::fuzz::CheckInputError(error, kFile, nlohmann::json::parse(text, nullptr, false));
  } catch (const std::exception& other) {
    Finding(std::string("exception other than InputError: ") + other.what());
  }
  return 0;
}
