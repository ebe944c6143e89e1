// GPIO lines behind DigitalOutput (with pulse spacing) and DigitalInput (with debounce) (private).
#pragma once

#include <cstdint>
#include <string>

#include <gpiod.h>

#include "glidepath/devices/digital_io.h"
#include "glidepath/drivers/gpio/gpio_driver.h"

namespace glidepath::drivers {

// An output line the caller has requested; released on destruction. `min_interval_ns`: a change
// waits until the previous change is that old (a step pulse's high and low time); `settle_ns`:
// a change waits that long after itself (direction set-up before the next step).
class GpioOutputLine final : public DigitalOutput {
 public:
  GpioOutputLine(gpiod_line* line, std::string name, int64_t min_interval_ns, int64_t settle_ns,
                 const MonotonicNs& clock, std::string& error_sink);
  ~GpioOutputLine();
  GpioOutputLine(const GpioOutputLine&) = delete;
  GpioOutputLine& operator=(const GpioOutputLine&) = delete;

  // Returns: kOk; kUnavailable when the kernel refused the value (the driver's last_error()).
  Status Set(bool active) override;

 private:
  void WaitUntil(int64_t deadline_ns) const;

  gpiod_line* line_;
  std::string name_;
  int64_t min_interval_ns_;
  int64_t settle_ns_;
  const MonotonicNs& clock_;
  std::string& error_sink_;
  bool changed_once_ = false;
  int64_t last_change_ns_ = 0;
};

// An input line read as its logical level (the kernel applies active-low). A new level counts
// once every read for `debounce_ns` has seen it; the first read is taken as it is.
class GpioInputLine final : public DigitalInput {
 public:
  GpioInputLine(gpiod_line* line, std::string name, int64_t debounce_ns, const MonotonicNs& clock,
                std::string& error_sink);
  ~GpioInputLine();
  GpioInputLine(const GpioInputLine&) = delete;
  GpioInputLine& operator=(const GpioInputLine&) = delete;

  // Returns: the debounced level; kUnavailable when the line cannot be read.
  Result<bool> Read() override;

 private:
  gpiod_line* line_;
  std::string name_;
  int64_t debounce_ns_;
  const MonotonicNs& clock_;
  std::string& error_sink_;
  bool seen_ = false;
  bool stable_ = false;
  bool candidate_ = false;
  int64_t candidate_since_ns_ = 0;
};

}  // namespace glidepath::drivers
