// GpioMap reader: defaults, per-line chips, and errors that name the file and the field.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "glidepath/drivers/gpio/gpio_map.h"
#include "glidepath/common/input_error.h"
#include "glidepath/drivers/map_node.h"

namespace glidepath::drivers::testing {
namespace {

nlohmann::json OneAxis() {
  return {{"chip", "gpiochip0"},
          {"axes", {{{"name", "x"}, {"step", {{"line", 2}}}, {"direction", {{"line", 3}}}}}}};
}

std::string ErrorOf(const nlohmann::json& json) {
  try {
    ParseGpioMap(json, "g.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(GpioMap, RefusesDuplicateKeysAndSaysHugeIntegersAreOutOfRange) {
  const auto error_of_text = [](const std::string& text) -> std::string {
    try {
      ParseGpioMap(ParseMapText(text, "g.json"), "g.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(error_of_text(R"({"chip": "gpiochip0", "axes": [{"name": "x", "step": {"line": 2, "line": 9},)"
                          R"( "direction": {"line": 3}}]})"),
            "g.json: /axes/0/step/line: duplicate key");
  EXPECT_EQ(error_of_text(R"({"chip": "gpiochip0", "axes": [{"name": "x", "step": {"line": 1e20},)"
                          R"( "direction": {"line": 3}}]})"),
            "g.json: /axes/0/step/line: must be in 0..65535 (is 1e+20)");
  EXPECT_EQ(error_of_text(R"({"chip": "gpiochip0", "axes": [{"name": "x", "step": {"line": 2.5}}]})"),
            "g.json: /axes/0/step/line: must be an integer (is a fraction)");
}

TEST(GpioMap, DefaultsAndPerLineChips) {
  nlohmann::json j = OneAxis();
  j["axes"][0]["enable"] = {{"chip", "/dev/gpiochip1"}, {"line", 0}, {"active_low", true}, {"drive", "open_drain"}};
  const GpioMap map = ParseGpioMap(j, "g.json");
  EXPECT_EQ(map.consumer, "glidepath");
  EXPECT_EQ(map.step_pulse_ns, 5000);
  EXPECT_EQ(map.direction_setup_ns, 5000);
  EXPECT_EQ(map.axes[0].step.chip, "gpiochip0");
  EXPECT_EQ(map.axes[0].step.chip_pointer, "/chip");
  EXPECT_EQ(map.axes[0].step.pointer, "/axes/0/step");
  EXPECT_EQ(map.axes[0].enable->chip, "/dev/gpiochip1");
  EXPECT_EQ(map.axes[0].enable->chip_pointer, "/axes/0/enable/chip");
  EXPECT_TRUE(map.axes[0].enable->active_low);
  EXPECT_EQ(map.axes[0].enable->drive, LineDrive::kOpenDrain);
  EXPECT_FALSE(map.estop.has_value());
}

TEST(GpioMap, ErrorsNameTheFileAndTheField) {
  nlohmann::json j = OneAxis();
  j["axes"][0]["direction"]["line"] = 2;
  EXPECT_EQ(ErrorOf(j), "g.json: /axes/0/direction/line: line 2 of gpiochip0 is already used by /axes/0/step");

  j = OneAxis();
  j.erase("chip");
  EXPECT_EQ(ErrorOf(j), "g.json: /axes/0/step: has no \"chip\", and the map has no default \"chip\"");

  j = OneAxis();
  j["inputs"] = {{"limits", {{{"axis", "y"}, {"end", "min"}, {"line", 4}}}}};
  EXPECT_EQ(ErrorOf(j), "g.json: /inputs/limits/0/axis: no axis is named \"y\"");

  j = OneAxis();
  j["inputs"] = {{"limits", {{{"axis", "x"}, {"end", "max"}, {"line", 4}}, {{"axis", "x"}, {"end", "max"}, {"line", 5}}}}};
  EXPECT_EQ(ErrorOf(j), "g.json: /inputs/limits/1/end: axis \"x\" already has a max limit");

  j = OneAxis();
  j["inputs"] = {{"estop", {{"line", 4}, {"bias", "pullup"}}}};
  EXPECT_EQ(ErrorOf(j), "g.json: /inputs/estop/bias: must be one of \"as_is\", \"disabled\", \"pull_up\", \"pull_down\" "
                        "(is \"pullup\")");

  j = OneAxis();
  j["inputs"] = {{"estop", {{"line", 4}, {"debounce_ms", 5000}}}};
  EXPECT_EQ(ErrorOf(j), "g.json: /inputs/estop/debounce_ms: must be in 0..1000 (is 5000)");

  j = OneAxis();
  j["axes"][0]["step"]["debounce_ms"] = 1;  // an input's field on an output
  EXPECT_NE(ErrorOf(j).find("g.json: /axes/0/step/debounce_ms: unknown field"), std::string::npos);

  j = OneAxis();
  j["outputs"] = {{"trigger", {{"line", 9}}}};
  EXPECT_EQ(ErrorOf(j), "g.json: /outputs/trigger: unknown field (the fields here are: camera_trigger)");

  j = OneAxis();
  j["axes"][0]["step"]["line"] = -1;
  EXPECT_EQ(ErrorOf(j), "g.json: /axes/0/step/line: must be in 0..65535 (is -1)");

  j = OneAxis();
  for (int i = 1; i < 9; ++i) {
    j["axes"].push_back({{"name", "a" + std::to_string(i)}, {"step", {{"line", 10 + 2 * i}}}, {"direction", {{"line", 11 + 2 * i}}}});
  }
  EXPECT_EQ(ErrorOf(j), "g.json: /axes: lists 9 axes; at most 8");
}

}  // namespace
}  // namespace glidepath::drivers::testing
