// GpioMap: which chip and line offset carries each step, direction, enable, input and trigger.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace glidepath::drivers {

enum class LineBias { kAsIs, kDisabled, kPullUp, kPullDown };
enum class LineDrive { kPushPull, kOpenDrain, kOpenSource };

struct LineMap {
  std::string chip;          // a libgpiod chip descriptor: "gpiochip0", "/dev/gpiochip0", "0" or a label
  std::string chip_pointer;  // where the chip was named in the map ("/chip" or the line's own "/chip")
  unsigned offset = 0;
  bool active_low = false;   // logical "active" is the low level (the kernel inverts)
  LineBias bias = LineBias::kAsIs;       // inputs
  int debounce_ms = 0;                   // inputs: a change counts once stable this long
  LineDrive drive = LineDrive::kPushPull;  // outputs
  std::string pointer;       // this line's object in the map, for messages
};

struct StepperAxisMap {
  std::string name;
  LineMap step;
  LineMap direction;  // active while counting up
  std::optional<LineMap> enable;
  std::optional<LineMap> limit_min;
  std::optional<LineMap> limit_max;
  std::optional<LineMap> home;
};

struct GpioMap {
  std::string file;
  std::string consumer = "glidepath";  // the name the kernel shows for our lines
  int64_t step_pulse_ns = 5000;        // minimum high and low time of a step pulse
  int64_t direction_setup_ns = 5000;   // wait after a direction change before the next step
  std::vector<StepperAxisMap> axes;    // in setpoint order; at most kDefaultMaxAxes
  std::optional<LineMap> estop;
  std::optional<LineMap> camera_trigger;
};

// Reads a GPIO map (format: drivers/gpio/README.md). Throws InputError naming file and field.
GpioMap LoadGpioMap(const std::string& path);
GpioMap ParseGpioMap(const nlohmann::json& json, const std::string& file);

}  // namespace glidepath::drivers
