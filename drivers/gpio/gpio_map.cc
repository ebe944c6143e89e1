// GpioMap reader: line objects, per-axis inputs, and no line used twice.
#include "glidepath/drivers/gpio/gpio_map.h"

#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "glidepath/devices/setpoint.h"
#include "glidepath/drivers/map_node.h"

namespace glidepath::drivers {

namespace {

enum class Direction { kInput, kOutput };

// Reads line objects; the caller checks the object's fields (a limit adds "axis" and "end").
struct LineReader {
  std::optional<std::string> default_chip;
  std::map<std::pair<std::string, unsigned>, std::string> used;  // (chip, offset) -> pointer

  LineMap Read(const MapNode& node, Direction direction) {
    LineMap line;
    line.pointer = node.pointer();
    if (auto chip = node.Find("chip")) {
      line.chip = chip->String();
      line.chip_pointer = chip->pointer();
    } else if (default_chip) {
      line.chip = *default_chip;
      line.chip_pointer = "/chip";
    } else {
      node.Fail("has no \"chip\", and the map has no default \"chip\"");
    }
    const MapNode offset = node["line"];
    line.offset = static_cast<unsigned>(offset.Integer(0, 65535));
    line.active_low = node.BooleanOr("active_low", false);
    if (direction == Direction::kInput) {
      if (auto bias = node.Find("bias")) {
        const std::string b = bias->OneOf({"as_is", "disabled", "pull_up", "pull_down"});
        line.bias = b == "disabled"    ? LineBias::kDisabled
                    : b == "pull_up"   ? LineBias::kPullUp
                    : b == "pull_down" ? LineBias::kPullDown
                                       : LineBias::kAsIs;
      }
      line.debounce_ms = static_cast<int>(node.IntegerOr("debounce_ms", 0, 0, 1000));
    } else if (auto drive = node.Find("drive")) {
      const std::string d = drive->OneOf({"push_pull", "open_drain", "open_source"});
      line.drive = d == "open_drain" ? LineDrive::kOpenDrain : d == "open_source" ? LineDrive::kOpenSource
                                                                                  : LineDrive::kPushPull;
    }
    const auto key = std::make_pair(line.chip, line.offset);
    const auto it = used.find(key);
    if (it != used.end()) {
      offset.Fail("line " + std::to_string(line.offset) + " of " + line.chip + " is already used by " + it->second);
    }
    used.emplace(key, node.pointer());
    return line;
  }

  LineMap Output(const MapNode& node) {
    node.AllowOnly({"chip", "line", "active_low", "drive"});
    return Read(node, Direction::kOutput);
  }
  LineMap Input(const MapNode& node) {
    node.AllowOnly({"chip", "line", "active_low", "bias", "debounce_ms"});
    return Read(node, Direction::kInput);
  }
};

StepperAxisMap& AxisNamed(GpioMap& map, const MapNode& name_node) {
  const std::string name = name_node.String();
  for (StepperAxisMap& axis : map.axes) {
    if (axis.name == name) return axis;
  }
  name_node.Fail("no axis is named \"" + name + "\"");
}

}  // namespace

GpioMap ParseGpioMap(const nlohmann::json& json, const std::string& file) {
  const MapNode root(json, file);
  root.AllowOnly({"chip", "consumer", "step_pulse_us", "direction_setup_us", "axes", "inputs", "outputs"});
  GpioMap map;
  map.file = file;
  LineReader lines;
  if (auto chip = root.Find("chip")) lines.default_chip = chip->String();
  if (auto consumer = root.Find("consumer")) map.consumer = consumer->String();
  map.step_pulse_ns = root.IntegerOr("step_pulse_us", map.step_pulse_ns / 1000, 0, 100000) * 1000;
  map.direction_setup_ns = root.IntegerOr("direction_setup_us", map.direction_setup_ns / 1000, 0, 100000) * 1000;

  const MapNode axes = root["axes"];
  if (axes.size() > static_cast<size_t>(kDefaultMaxAxes)) {
    axes.Fail("lists " + std::to_string(axes.size()) + " axes; at most " + std::to_string(kDefaultMaxAxes));
  }
  for (size_t i = 0; i < axes.size(); ++i) {
    const MapNode node = axes[i];
    node.AllowOnly({"name", "step", "direction", "enable"});
    StepperAxisMap axis;
    axis.name = node["name"].String();
    for (const StepperAxisMap& other : map.axes) {
      if (other.name == axis.name) node["name"].Fail("\"" + axis.name + "\" names two axes");
    }
    axis.step = lines.Output(node["step"]);
    axis.direction = lines.Output(node["direction"]);
    if (auto enable = node.Find("enable")) axis.enable = lines.Output(*enable);
    map.axes.push_back(std::move(axis));
  }

  if (auto inputs = root.Find("inputs")) {
    inputs->AllowOnly({"estop", "limits", "homes"});
    if (auto estop = inputs->Find("estop")) map.estop = lines.Input(*estop);
    if (auto limits = inputs->Find("limits")) {
      for (size_t i = 0; i < limits->size(); ++i) {
        const MapNode node = (*limits)[i];
        node.AllowOnly({"axis", "end", "chip", "line", "active_low", "bias", "debounce_ms"});
        StepperAxisMap& axis = AxisNamed(map, node["axis"]);
        const bool at_max = node["end"].OneOf({"min", "max"}) == "max";
        std::optional<LineMap>& slot = at_max ? axis.limit_max : axis.limit_min;
        if (slot) node["end"].Fail("axis \"" + axis.name + "\" already has a " + (at_max ? "max" : "min") + " limit");
        slot = lines.Read(node, Direction::kInput);
      }
    }
    if (auto homes = inputs->Find("homes")) {
      for (size_t i = 0; i < homes->size(); ++i) {
        const MapNode node = (*homes)[i];
        node.AllowOnly({"axis", "chip", "line", "active_low", "bias", "debounce_ms"});
        StepperAxisMap& axis = AxisNamed(map, node["axis"]);
        if (axis.home) node["axis"].Fail("axis \"" + axis.name + "\" already has a home input");
        axis.home = lines.Read(node, Direction::kInput);
      }
    }
  }
  if (auto outputs = root.Find("outputs")) {
    outputs->AllowOnly({"camera_trigger"});
    if (auto trigger = outputs->Find("camera_trigger")) map.camera_trigger = lines.Output(*trigger);
  }
  return map;
}

GpioMap LoadGpioMap(const std::string& path) { return ParseGpioMap(LoadMapFile(path), path); }

}  // namespace glidepath::drivers
