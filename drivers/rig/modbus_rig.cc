// ModbusRig: the Modbus driver as a HardwareRig: start-position check, reordering, settle, disable.
#include "rigs.h"

#include <utility>

#include "axis_order.h"
#include "glidepath/drivers/modbus/modbus_driver.h"

namespace glidepath::drivers {

namespace {

class ModbusRig final : public HardwareRig {
 public:
  ModbusRig(ModbusMap map, const std::vector<std::string>& axis_names, uint32_t tick_hz)
      : order_(MatchAxes(MapNames(map), axis_names, map.file)), driver_(std::move(map), tick_hz),
        sink_(driver_, order_) {
    warnings_ = driver_.warnings();
  }

  Status Start(Span<const int32_t> start_counts) override {
    if (start_counts.size() != order_.size()) return Status::InvalidArgument();
    // The positions are checked before anything is enabled: a drive standing elsewhere never
    // gets power.
    if (!driver_.Connect().ok()) return Status::Unavailable();
    for (size_t s = 0; s < order_.size(); ++s) {
      const AxisMap& axis = driver_.map().axes[order_[s]];
      const int64_t tolerance = axis.max_following_error > 0 ? axis.max_following_error
                                                             : driver_.map().settle.tolerance_counts;
      const int64_t stands = driver_.initial_positions()[order_[s]];
      const int64_t off = stands - start_counts[s];
      if (off > tolerance || -off > tolerance) {
        start_error_ = "modbus axis \"" + axis.name + "\" stands at " + std::to_string(stands) +
                       " counts but the plan starts at " + std::to_string(start_counts[s]) + " (tolerance " +
                       std::to_string(tolerance) + "): move it to the start, or start the plan where it stands";
        return Status::Unavailable();
      }
    }
    return driver_.Enable();
  }

  SetpointSink& sink() override { return sink_; }
  Status Finish() override { return driver_.Finish(); }

  void Stop() override {
    if (!driver_.Disable().ok()) {
      for (const std::string& e : driver_.disable_errors()) stop_errors_ += "; disabling: " + e;
    }
  }

  std::string error() const override {
    std::string first = !start_error_.empty() ? start_error_ : driver_.fault() ? driver_.fault()->Message() : "";
    return first + stop_errors_;
  }

 private:
  static std::vector<std::string> MapNames(const ModbusMap& map) {
    std::vector<std::string> names;
    for (const AxisMap& a : map.axes) names.push_back(a.name);
    return names;
  }

  std::vector<size_t> order_;  // before driver_: the names are checked before anything is built
  ModbusDriver driver_;
  ReorderingSink sink_;
  std::string start_error_;
  std::string stop_errors_;
};

}  // namespace

std::unique_ptr<HardwareRig> CreateModbusRig(const std::string& path, const std::vector<std::string>& axis_names,
                                             uint32_t tick_hz) {
  return std::make_unique<ModbusRig>(LoadModbusMap(path), axis_names, tick_hz);
}

}  // namespace glidepath::drivers
