// ParseMachine: the machine file's axes checked for G-code, and its "gcode" object.
#include "glidepath/host/gcode/machine.h"

#include <cctype>

#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"
#include "glidepath/host/scenario/json_input.h"

namespace glidepath::host {

namespace {

constexpr char kLetters[] = "XYZABC";

void ReadAxes(Machine& machine) {
  const Scenario& s = machine.scenario;
  GcodeMachine& g = machine.gcode;
  g.axis_count = static_cast<int>(s.axes.size());
  std::optional<std::string> linear_unit;
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    const AxisSpec& axis = s.axes[a];
    const std::string name_at = JsonPointerAppend(axis.pointer, "name");
    int letter = -1;
    if (axis.name.size() == 1) {
      for (int i = 0; i < 6; ++i) {
        if (std::toupper(static_cast<unsigned char>(axis.name[0])) == kLetters[i]) letter = i;
      }
    }
    if (letter < 0) throw InputError(s.file, name_at, "a G-code machine's axes are named X, Y, Z, A, B or C");
    if (g.axis_of_letter[letter] >= 0) throw InputError(s.file, name_at, std::string("a second ") + kLetters[letter] + " axis");
    g.axis_of_letter[letter] = static_cast<int>(a);
    if (!axis.v_max) throw InputError(s.file, axis.pointer, "a G-code machine's axes need v_max");
    if (!axis.a_max) throw InputError(s.file, axis.pointer, "a G-code machine's axes need a_max");
    if (letter < 3) {
      if (axis.unit != "mm" && axis.unit != "in") throw InputError(s.file, JsonPointerAppend(axis.pointer, "unit"), "a linear axis is in \"mm\" or \"in\"");
      if (linear_unit && *linear_unit != axis.unit) {
        throw InputError(s.file, JsonPointerAppend(axis.pointer, "unit"), "the linear axes share one unit (" + *linear_unit + " before)");
      }
      linear_unit = axis.unit;
    }
    g.counts_per_unit.push_back(axis.counts_per_unit);
    g.min.push_back(axis.min);
    g.max.push_back(axis.max);
  }
  g.inches = linear_unit && *linear_unit == "in";
  g.blend = g.inches ? 0.0004 : 0.01;
}

void ReadSettings(Machine& machine, const nlohmann::json& value) {
  const std::string& file = machine.scenario.file;
  const JsonFields fields(value, file, "/gcode", {"blend", "start", "pause_s", "trigger_pulse_s"});
  GcodeMachine& g = machine.gcode;
  g.blend = fields.OptionalNonNegativeNumber("blend").value_or(g.blend);
  g.pause_s = fields.OptionalNonNegativeNumber("pause_s").value_or(0.0);
  machine.trigger_pulse_s = fields.OptionalPositiveNumber("trigger_pulse_s").value_or(machine.trigger_pulse_s);
  if (fields.Has("start")) {
    const nlohmann::json& start = fields.Array("start");
    if (start.size() != static_cast<std::size_t>(g.axis_count)) fields.Fail("start", "needs one number per axis");
    for (std::size_t a = 0; a < start.size(); ++a) {
      g.start[a] = NumberAt(start[a], file, JsonPointerAppend("/gcode/start", a));
    }
  }
}

}  // namespace

Machine ParseMachine(const std::string& text, const std::string& file, std::optional<uint32_t> tick_hz) {
  Machine machine;
  std::optional<nlohmann::json> gcode;
  machine.scenario = ParseMachineScenario(text, file, tick_hz, &gcode);
  ReadAxes(machine);
  if (gcode) ReadSettings(machine, *gcode);
  for (int a = 0; a < machine.gcode.axis_count; ++a) {
    const AxisSpec& axis = machine.scenario.axes[a];
    const double at = machine.gcode.start[a];
    if ((axis.min && at < *axis.min) || (axis.max && at > *axis.max)) {
      throw InputError(file, gcode ? JsonPointerAppend("/gcode/start", static_cast<std::size_t>(a)) : axis.pointer,
                       "the machine would start outside axis " + axis.name + "'s min/max");
    }
  }
  return machine;
}

Machine ReadMachineFile(const std::string& file, std::optional<uint32_t> tick_hz) {
  return ParseMachine(ReadTextFile(file), file, tick_hz);
}

}  // namespace glidepath::host
