// GpioRig: the GPIO driver as a HardwareRig: steppers in scenario order, lines by role.
#include "rigs.h"

#include "axis_order.h"
#include "glidepath/drivers/gpio/gpio_driver.h"

namespace glidepath::drivers {

namespace {

class GpioRig final : public HardwareRig {
 public:
  GpioRig(const GpioMap& map, const std::vector<std::string>& axis_names)
      : order_(MatchAxes(MapNames(map), axis_names, map.file)), driver_(map), sink_(driver_.steppers(), order_) {}

  Status Start(Span<const int32_t> start_counts) override {
    if (start_counts.size() != order_.size()) return Status::InvalidArgument();
    for (size_t s = 0; s < order_.size(); ++s) GLIDEPATH_TRY(driver_.SetPosition(order_[s], start_counts[s]));
    return driver_.EnableAll(true);
  }

  SetpointSink& sink() override { return sink_; }
  Status Finish() override { return Status::Ok(); }  // the pulses of every tick went out in its Write
  void Stop() override { driver_.EnableAll(false).IgnoreError(); }  // last_error() keeps a failure
  std::string error() const override { return driver_.last_error(); }

  DigitalInput* estop() override { return driver_.estop(); }
  DigitalInput* limit_min(size_t axis) override { return driver_.limit_min(order_.at(axis)); }
  DigitalInput* limit_max(size_t axis) override { return driver_.limit_max(order_.at(axis)); }
  DigitalInput* home(size_t axis) override { return driver_.home(order_.at(axis)); }
  DigitalOutput* trigger() override { return driver_.camera_trigger(); }

 private:
  static std::vector<std::string> MapNames(const GpioMap& map) {
    std::vector<std::string> names;
    for (const StepperAxisMap& a : map.axes) names.push_back(a.name);
    return names;
  }

  std::vector<size_t> order_;  // before driver_: the names are checked before any line is requested
  GpioDriver driver_;
  ReorderingSink sink_;
};

}  // namespace

std::unique_ptr<HardwareRig> CreateGpioRig(const std::string& path, const std::vector<std::string>& axis_names) {
  return std::make_unique<GpioRig>(LoadGpioMap(path), axis_names);
}

}  // namespace glidepath::drivers
