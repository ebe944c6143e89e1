// GpioDriver: stepper step/dir outputs, enables, e-stop/limit/home inputs, camera trigger (libgpiod v1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "glidepath/base/status.h"
#include "glidepath/devices/digital_io.h"
#include "glidepath/devices/setpoint_sink.h"
#include "glidepath/devices/step_dir.h"
#include "glidepath/drivers/gpio/gpio_map.h"

struct gpiod_chip;

namespace glidepath::drivers {

// A monotonic clock in nanoseconds: pulse spacing and input debounce read it. Tests pass a fake.
using MonotonicNs = std::function<int64_t()>;
int64_t SystemMonotonicNs();

class GpioOutputLine;
class GpioInputLine;

// Requests every line of the map at construction and releases them at destruction. The stepper
// sink is the core's StepDirSink over the step/direction lines: exactly |change| pulses per tick
// and axis, direction first; each step line keeps its pulses step_pulse_us high and low (a busy
// wait in Set), and a direction change waits direction_setup_us before the next step.
// Outputs start inactive. Not thread-safe.
class GpioDriver {
 public:
  // Throws InputError(map file, pointer, message) when a chip cannot be opened, a line offset does
  // not exist on its chip, or a line cannot be requested (busy, or refused by the kernel).
  explicit GpioDriver(const GpioMap& map, MonotonicNs clock = SystemMonotonicNs);
  ~GpioDriver();
  GpioDriver(const GpioDriver&) = delete;
  GpioDriver& operator=(const GpioDriver&) = delete;

  size_t axis_count() const { return axis_names_.size(); }
  const std::string& axis_name(size_t axis) const { return axis_names_[axis]; }

  // The stepper outputs, one axis per map axis, in map order. Write returns kUnavailable when a
  // line could not be set (last_error() says which); positions stay exact (see StepDirSink).
  SetpointSink& steppers();
  int32_t position(size_t axis) const;
  // Returns: kOk; kOutOfRange for a bad axis.
  Status SetPosition(size_t axis, int32_t counts);

  // Sets every enable line. Returns: kOk; kUnavailable when a line could not be set.
  Status EnableAll(bool on);

  // Lines by role; nullptr when the map has none.
  DigitalOutput* enable(size_t axis) const;
  DigitalOutput* camera_trigger() const;
  DigitalInput* estop() const;
  DigitalInput* limit_min(size_t axis) const;
  DigitalInput* limit_max(size_t axis) const;
  DigitalInput* home(size_t axis) const;

  // The last line failure: "GPIO line 17 of gpiochip0 (/axes/0/step): set: Input/output error".
  const std::string& last_error() const { return last_error_; }

 private:
  struct ChipCloser {
    void operator()(gpiod_chip* chip) const;
  };
  gpiod_chip* Chip(const LineMap& line);
  std::unique_ptr<GpioOutputLine> Output(const LineMap& line, int64_t min_interval_ns, int64_t settle_ns);
  std::unique_ptr<GpioInputLine> Input(const LineMap& line);

  std::string file_;
  std::string consumer_;
  MonotonicNs clock_;
  std::string last_error_;
  // Declared before the lines, so that the lines are released before their chips close.
  std::vector<std::pair<std::string, std::unique_ptr<gpiod_chip, ChipCloser>>> chips_;
  std::vector<std::string> axis_names_;
  std::vector<std::unique_ptr<GpioOutputLine>> step_, direction_, enable_;
  std::vector<std::unique_ptr<GpioInputLine>> limit_min_, limit_max_, home_;
  std::unique_ptr<GpioInputLine> estop_;
  std::unique_ptr<GpioOutputLine> camera_trigger_;
  std::unique_ptr<StepDirSink<kDefaultMaxAxes>> steppers_;
};

}  // namespace glidepath::drivers
