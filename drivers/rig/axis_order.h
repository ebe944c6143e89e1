// Axis order: the map's axes matched to the scenario's by name, and a sink that reorders (private).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "glidepath/devices/setpoint_sink.h"

namespace glidepath::drivers {

// For each scenario axis, the index of the map axis of the same name. Throws InputError(file, ...)
// when the two sets of names differ: an extra map axis at its "/axes/N/name", a missing one at
// "/axes".
std::vector<size_t> MatchAxes(const std::vector<std::string>& map_names, const std::vector<std::string>& scenario_names,
                              const std::string& file);

// Takes setpoints in scenario order and hands them to `inner` in map order.
class ReorderingSink final : public SetpointSink {
 public:
  ReorderingSink(SetpointSink& inner, std::vector<size_t> map_index_of_scenario_axis);

  // Returns: kInvalidArgument for a wrong axis count; otherwise what `inner` returns.
  Status Write(uint64_t tick, Span<const AxisSetpoint> axes) override;

 private:
  SetpointSink& inner_;
  std::vector<size_t> map_index_;
  std::vector<AxisSetpoint> buffer_;
};

}  // namespace glidepath::drivers
