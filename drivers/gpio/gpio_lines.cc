// GPIO lines: set/get through libgpiod, busy-wait pulse spacing, time-based debounce.
#include "gpio_lines.h"

#include <cerrno>
#include <cstring>
#include <utility>

namespace glidepath::drivers {

GpioOutputLine::GpioOutputLine(gpiod_line* line, std::string name, int64_t min_interval_ns, int64_t settle_ns,
                               const MonotonicNs& clock, std::string& error_sink)
    : line_(line), name_(std::move(name)), min_interval_ns_(min_interval_ns), settle_ns_(settle_ns),
      clock_(clock), error_sink_(error_sink) {}

GpioOutputLine::~GpioOutputLine() { gpiod_line_release(line_); }

void GpioOutputLine::WaitUntil(int64_t deadline_ns) const {
  // Microseconds: a sleep would overshoot by far more than it waits.
  while (clock_() < deadline_ns) {
  }
}

Status GpioOutputLine::Set(bool active) {
  if (changed_once_ && min_interval_ns_ > 0) WaitUntil(last_change_ns_ + min_interval_ns_);
  if (gpiod_line_set_value(line_, active ? 1 : 0) != 0) {
    error_sink_ = name_ + ": set: " + std::strerror(errno);
    return Status::Unavailable();
  }
  last_change_ns_ = clock_();
  changed_once_ = true;
  if (settle_ns_ > 0) WaitUntil(last_change_ns_ + settle_ns_);
  return Status::Ok();
}

GpioInputLine::GpioInputLine(gpiod_line* line, std::string name, int64_t debounce_ns, const MonotonicNs& clock,
                             std::string& error_sink)
    : line_(line), name_(std::move(name)), debounce_ns_(debounce_ns), clock_(clock), error_sink_(error_sink) {}

GpioInputLine::~GpioInputLine() { gpiod_line_release(line_); }

Result<bool> GpioInputLine::Read() {
  const int value = gpiod_line_get_value(line_);
  if (value < 0) {
    error_sink_ = name_ + ": read: " + std::strerror(errno);
    return Status::Unavailable();
  }
  const bool level = value == 1;
  const int64_t now = clock_();
  if (!seen_) {
    seen_ = true;
    stable_ = candidate_ = level;
    candidate_since_ns_ = now;
    return stable_;
  }
  if (level != candidate_) {
    candidate_ = level;
    candidate_since_ns_ = now;
  }
  if (candidate_ != stable_ && now - candidate_since_ns_ >= debounce_ns_) stable_ = candidate_;
  return stable_;
}

}  // namespace glidepath::drivers
