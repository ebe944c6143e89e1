// GpioDriver: opens chips, requests lines with the map's flags, wires the step generator.
#include "glidepath/drivers/gpio/gpio_driver.h"

#include <time.h>

#include <cerrno>
#include <cstring>

#include "glidepath/drivers/input_error.h"
#include "gpio_lines.h"

namespace glidepath::drivers {

namespace {

int RequestFlags(const LineMap& line) {
  int flags = line.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  switch (line.bias) {
    case LineBias::kAsIs: break;
    case LineBias::kDisabled: flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE; break;
    case LineBias::kPullUp: flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP; break;
    case LineBias::kPullDown: flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN; break;
  }
  switch (line.drive) {
    case LineDrive::kPushPull: break;
    case LineDrive::kOpenDrain: flags |= GPIOD_LINE_REQUEST_FLAG_OPEN_DRAIN; break;
    case LineDrive::kOpenSource: flags |= GPIOD_LINE_REQUEST_FLAG_OPEN_SOURCE; break;
  }
  return flags;
}

std::string LineName(const LineMap& line) {
  return "GPIO line " + std::to_string(line.offset) + " of " + line.chip + " (" + line.pointer + ")";
}

template <typename Line>
Line* Get(const std::vector<std::unique_ptr<Line>>& lines, size_t axis) {
  return axis < lines.size() ? lines[axis].get() : nullptr;
}

}  // namespace

int64_t SystemMonotonicNs() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return int64_t{now.tv_sec} * 1000000000 + now.tv_nsec;
}

void GpioDriver::ChipCloser::operator()(gpiod_chip* chip) const { gpiod_chip_close(chip); }

gpiod_chip* GpioDriver::Chip(const LineMap& line) {
  for (auto& [name, chip] : chips_) {
    if (name == line.chip) return chip.get();
  }
  gpiod_chip* chip = gpiod_chip_open_lookup(line.chip.c_str());
  if (chip == nullptr) {
    throw InputError(file_, line.chip_pointer,
                   "cannot open GPIO chip \"" + line.chip + "\": " + std::strerror(errno) +
                       " (give a name such as gpiochip0, a /dev path, a number or a label; `gpiodetect` lists them)");
  }
  chips_.emplace_back(line.chip, std::unique_ptr<gpiod_chip, ChipCloser>(chip));
  return chip;
}

namespace {

// Requests one line; throws InputError at the line's map entry when it cannot.
gpiod_line* Request(gpiod_chip* chip, const LineMap& line, const std::string& file, const std::string& consumer,
                    bool output) {
  const unsigned count = gpiod_chip_num_lines(chip);
  if (line.offset >= count) {
    throw InputError(file, line.pointer + "/line",
                   line.chip + " has " + std::to_string(count) + " lines (0.." + std::to_string(count - 1) +
                       "): there is no line " + std::to_string(line.offset));
  }
  gpiod_line* handle = gpiod_chip_get_line(chip, line.offset);
  if (handle == nullptr) {
    throw InputError(file, line.pointer + "/line",
                   "cannot get line " + std::to_string(line.offset) + " of " + line.chip + ": " + std::strerror(errno));
  }
  gpiod_line_request_config config{};
  config.consumer = consumer.c_str();
  config.request_type = output ? GPIOD_LINE_REQUEST_DIRECTION_OUTPUT : GPIOD_LINE_REQUEST_DIRECTION_INPUT;
  config.flags = RequestFlags(line);
  if (gpiod_line_request(handle, &config, 0) != 0) {
    const int err = errno;
    std::string why = "cannot request line " + std::to_string(line.offset) + " of " + line.chip + " as " +
                      (output ? "output" : "input") + ": " + std::strerror(err);
    if (err == EBUSY) {
      const char* user = gpiod_line_consumer(handle);
      why = "line " + std::to_string(line.offset) + " of " + line.chip + " is busy" +
            (user != nullptr ? std::string(" (used by \"") + user + "\")" : std::string());
    }
    throw InputError(file, line.pointer, why);
  }
  return handle;
}

}  // namespace

std::unique_ptr<GpioOutputLine> GpioDriver::Output(const LineMap& line, int64_t min_interval_ns, int64_t settle_ns) {
  gpiod_line* handle = Request(Chip(line), line, file_, consumer_, true);
  return std::make_unique<GpioOutputLine>(handle, LineName(line), min_interval_ns, settle_ns, clock_, last_error_);
}

std::unique_ptr<GpioInputLine> GpioDriver::Input(const LineMap& line) {
  gpiod_line* handle = Request(Chip(line), line, file_, consumer_, false);
  return std::make_unique<GpioInputLine>(handle, LineName(line), int64_t{line.debounce_ms} * 1000000, clock_,
                                         last_error_);
}

GpioDriver::GpioDriver(const GpioMap& map, MonotonicNs clock)
    : file_(map.file), consumer_(map.consumer), clock_(std::move(clock)) {
  std::vector<StepDirLines> wiring;
  for (const StepperAxisMap& axis : map.axes) {
    axis_names_.push_back(axis.name);
    step_.push_back(Output(axis.step, map.step_pulse_ns, 0));
    direction_.push_back(Output(axis.direction, 0, map.direction_setup_ns));
    enable_.push_back(axis.enable ? Output(*axis.enable, 0, 0) : nullptr);
    limit_min_.push_back(axis.limit_min ? Input(*axis.limit_min) : nullptr);
    limit_max_.push_back(axis.limit_max ? Input(*axis.limit_max) : nullptr);
    home_.push_back(axis.home ? Input(*axis.home) : nullptr);
    wiring.push_back({step_.back().get(), direction_.back().get()});
  }
  if (map.estop) estop_ = Input(*map.estop);
  if (map.camera_trigger) camera_trigger_ = Output(*map.camera_trigger, 0, 0);
  steppers_ = std::make_unique<StepDirSink<kDefaultMaxAxes>>(Span<const StepDirLines>(wiring.data(), wiring.size()));
}

GpioDriver::~GpioDriver() = default;

SetpointSink& GpioDriver::steppers() { return *steppers_; }
int32_t GpioDriver::position(size_t axis) const { return steppers_->position(axis); }
Status GpioDriver::SetPosition(size_t axis, int32_t counts) { return steppers_->SetPosition(axis, counts); }

Status GpioDriver::EnableAll(bool on) {
  for (const auto& line : enable_) {
    if (line) GLIDEPATH_TRY(line->Set(on));
  }
  return Status::Ok();
}

DigitalOutput* GpioDriver::enable(size_t axis) const { return Get(enable_, axis); }
DigitalOutput* GpioDriver::camera_trigger() const { return camera_trigger_.get(); }
DigitalInput* GpioDriver::estop() const { return estop_.get(); }
DigitalInput* GpioDriver::limit_min(size_t axis) const { return Get(limit_min_, axis); }
DigitalInput* GpioDriver::limit_max(size_t axis) const { return Get(limit_max_, axis); }
DigitalInput* GpioDriver::home(size_t axis) const { return Get(home_, axis); }

}  // namespace glidepath::drivers
