// Axis order: name matching with messages that list the scenario's axes, and the reordering.
#include "axis_order.h"

#include <utility>

#include "glidepath/drivers/input_error.h"

namespace glidepath::drivers {

std::vector<size_t> MatchAxes(const std::vector<std::string>& map_names, const std::vector<std::string>& scenario_names,
                              const std::string& file) {
  std::string list;
  for (const std::string& n : scenario_names) list += (list.empty() ? "" : ", ") + n;
  for (size_t m = 0; m < map_names.size(); ++m) {
    bool found = false;
    for (const std::string& n : scenario_names) found = found || n == map_names[m];
    if (!found) {
      throw InputError(file, "/axes/" + std::to_string(m) + "/name",
                     "\"" + map_names[m] + "\" is not an axis of the scenario (its axes: " + list + ")");
    }
  }
  std::vector<size_t> index;
  for (const std::string& n : scenario_names) {
    size_t m = 0;
    while (m < map_names.size() && map_names[m] != n) ++m;
    if (m == map_names.size()) {
      throw InputError(file, "/axes", "has no axis \"" + n + "\" (the scenario's axes: " + list + ")");
    }
    index.push_back(m);
  }
  return index;
}

ReorderingSink::ReorderingSink(SetpointSink& inner, std::vector<size_t> map_index_of_scenario_axis)
    : inner_(inner), map_index_(std::move(map_index_of_scenario_axis)), buffer_(map_index_.size()) {}

Status ReorderingSink::Write(uint64_t tick, Span<const AxisSetpoint> axes) {
  if (axes.size() != map_index_.size()) return Status::InvalidArgument();
  for (size_t s = 0; s < axes.size(); ++s) buffer_[map_index_[s]] = axes[s];
  return inner_.Write(tick, Span<const AxisSetpoint>(buffer_.data(), buffer_.size()));
}

}  // namespace glidepath::drivers
