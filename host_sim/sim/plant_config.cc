// PlantConfig: defaults, "servo" and "stepper" for all, "stepper_axes", per-axis overrides.
#include "glidepath/host/sim/plant_config.h"

#include "glidepath/host/sim/json_fields.h"
#include "glidepath/host/support/input_error.h"

namespace glidepath::host {

namespace {

using json_fields::Positive;
using json_fields::Token;

const std::initializer_list<const char*> kServoKeys = {"natural_hz", "damping", "v_limit", "a_limit",
                                                       "following_error_limit"};

// Applies the servo keys present in `object` (units converted to counts by `scale`).
void ApplyServo(const nlohmann::json& object, const std::string& file, const std::string& pointer,
                double scale, ServoSettings* servo) {
  if (object.contains("natural_hz")) {
    servo->natural_hz = Positive(object["natural_hz"], file, pointer + "/natural_hz");
  }
  if (object.contains("damping")) {
    servo->damping = Positive(object["damping"], file, pointer + "/damping");
  }
  if (object.contains("v_limit")) {
    servo->velocity_limit = scale * Positive(object["v_limit"], file, pointer + "/v_limit");
  }
  if (object.contains("a_limit")) {
    servo->acceleration_limit = scale * Positive(object["a_limit"], file, pointer + "/a_limit");
  }
  if (object.contains("following_error_limit")) {
    servo->following_error_limit =
        scale * Positive(object["following_error_limit"], file, pointer + "/following_error_limit");
  }
}

void ApplyStepper(const nlohmann::json& object, const std::string& file, const std::string& pointer,
                  StepperSettings* stepper) {
  if (object.contains("max_step_hz")) {
    stepper->max_step_hz = Positive(object["max_step_hz"], file, pointer + "/max_step_hz");
  }
}

}  // namespace

PlantConfig ParsePlantConfig(const nlohmann::json* sim, const std::string& file,
                             const SimProgram& program) {
  PlantConfig config;
  config.axes.resize(program.axes.size());
  if (sim == nullptr) return config;
  json_fields::RequireObject(*sim, file, "/sim", {"servo", "stepper", "stepper_axes", "axes"});

  if (sim->contains("stepper_axes")) {
    const nlohmann::json& names = (*sim)["stepper_axes"];
    if (!names.is_array()) throw InputError(file, "/sim/stepper_axes", "expected an array of axis names");
    for (size_t k = 0; k < names.size(); ++k) {
      const std::string pointer = "/sim/stepper_axes/" + std::to_string(k);
      const std::string name = json_fields::String(names[k], file, pointer);
      const int axis = program.AxisIndex(name);
      if (axis < 0) throw InputError(file, pointer, "no axis is named \"" + name + "\"");
      if (config.axes[axis].stepper) throw InputError(file, pointer, "axis \"" + name + "\" is listed twice");
      config.axes[axis].stepper = true;
    }
  }

  if (sim->contains("servo")) {
    json_fields::RequireObject((*sim)["servo"], file, "/sim/servo", kServoKeys);
  }
  if (sim->contains("stepper")) {
    json_fields::RequireObject((*sim)["stepper"], file, "/sim/stepper", {"max_step_hz"});
  }
  for (size_t i = 0; i < program.axes.size(); ++i) {
    if (sim->contains("servo")) {
      ApplyServo((*sim)["servo"], file, "/sim/servo", program.axes[i].counts_per_unit,
                 &config.axes[i].servo);
    }
    if (sim->contains("stepper")) {
      ApplyStepper((*sim)["stepper"], file, "/sim/stepper", &config.axes[i].stepper_settings);
    }
  }

  if (sim->contains("axes")) {
    const nlohmann::json& axes = (*sim)["axes"];
    if (!axes.is_object()) throw InputError(file, "/sim/axes", "expected an object keyed by axis name");
    for (const auto& item : axes.items()) {
      const std::string pointer = "/sim/axes/" + Token(item.key());
      const int axis = program.AxisIndex(item.key());
      if (axis < 0) throw InputError(file, pointer, "no axis is named \"" + item.key() + "\"");
      AxisPlant& plant = config.axes[axis];
      if (plant.stepper) {
        json_fields::RequireObject(item.value(), file, pointer, {"max_step_hz"});
        ApplyStepper(item.value(), file, pointer, &plant.stepper_settings);
      } else {
        json_fields::RequireObject(item.value(), file, pointer, kServoKeys);
        ApplyServo(item.value(), file, pointer, program.axes[axis].counts_per_unit, &plant.servo);
      }
    }
  }
  return config;
}

}  // namespace glidepath::host
