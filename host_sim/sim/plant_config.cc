// PlantConfig: defaults, "servo" and "stepper" for all, "stepper_axes", per-axis overrides.
#include "glidepath/host/sim/plant_config.h"

#include "glidepath/host/scenario/json_input.h"
#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"

namespace glidepath::host {

namespace {

// A loop too stiff for the fake's integrator would diverge to NaN (natural_hz 1e12): refused at
// the key that made it so.
void CheckIntegrable(const JsonFields& fields, const ServoSettings& servo, uint32_t tick_hz) {
  double max_hz = 0.0;
  if (ServoIntegrable(servo, tick_hz, &max_hz)) return;
  fields.Fail(fields.Has("natural_hz") ? "natural_hz" : "damping",
              "natural_hz " + MessageNumber(servo.natural_hz) + " with damping " + MessageNumber(servo.damping) +
                  " is too stiff for the simulated drive at " + std::to_string(tick_hz) +
                  " Hz: at this damping natural_hz may be at most " + MessageNumber(max_hz) + " (" +
                  std::to_string(kMaxServoSubsteps) + " integration steps per tick)");
}

// Applies the servo keys present in `fields` (units converted to counts by `scale`).
void ApplyServo(const JsonFields& fields, double scale, uint32_t tick_hz, ServoSettings* servo) {
  if (auto v = fields.OptionalPositiveNumber("natural_hz")) servo->natural_hz = *v;
  if (auto v = fields.OptionalPositiveNumber("damping")) servo->damping = *v;
  CheckIntegrable(fields, *servo, tick_hz);
  if (auto v = fields.OptionalPositiveNumber("v_limit")) servo->velocity_limit = scale * *v;
  if (auto v = fields.OptionalPositiveNumber("a_limit")) servo->acceleration_limit = scale * *v;
  if (auto v = fields.OptionalPositiveNumber("following_error_limit")) {
    servo->following_error_limit = scale * *v;
  }
}

void ApplyStepper(const JsonFields& fields, StepperSettings* stepper) {
  if (auto v = fields.OptionalPositiveNumber("max_step_hz")) stepper->max_step_hz = *v;
}

// A mount's mode: refused outside the range the spring load can be stepped and watched in.
ResonanceSettings ParseResonance(const JsonFields& axis, uint32_t tick_hz) {
  const JsonFields fields(axis.Get("resonance"), axis.file(), axis.PointerOf("resonance"),
                          {"freq_hz", "damping"});
  ResonanceSettings resonance;
  resonance.freq_hz = fields.PositiveNumber("freq_hz");
  const double max_hz = MaxResonanceHz(tick_hz);
  if (resonance.freq_hz < kMinResonanceHz || resonance.freq_hz > max_hz) {
    fields.Fail("freq_hz", "a resonance of " + MessageNumber(resonance.freq_hz) +
                               " Hz is outside " + MessageNumber(kMinResonanceHz) + " .. " +
                               MessageNumber(max_hz) + " Hz at " + std::to_string(tick_hz) +
                               " Hz ticks (slower could not be watched ringing " + "within " +
                               MessageNumber(kMaxResonanceSettleS) + " s; faster is more than " +
                               "the simulated drive's radians per tick)");
  }
  if (auto z = fields.OptionalNonNegativeNumber("damping")) {
    if (!(*z < 1.0))
      fields.Fail("damping",
                  "a resonance's damping ratio must be in [0, 1), not " + MessageNumber(*z));
    resonance.damping = *z;
  }
  return resonance;
}

const std::initializer_list<const char*> kServoKeys = {"natural_hz", "damping", "v_limit", "a_limit",
                                                       "following_error_limit"};
const std::initializer_list<const char*> kServoAxisKeys = {
    "natural_hz", "damping", "v_limit", "a_limit", "following_error_limit", "resonance"};
const std::initializer_list<const char*> kStepperAxisKeys = {"max_step_hz", "resonance"};

}  // namespace

PlantConfig ParsePlantConfig(const nlohmann::json* sim, const std::string& file,
                             const SimProgram& program) {
  PlantConfig config;
  config.axes.resize(program.axes.size());
  if (sim == nullptr) return config;
  const JsonFields fields(*sim, file, "/sim", {"servo", "stepper", "stepper_axes", "axes"});

  if (fields.Has("stepper_axes")) {
    const nlohmann::json& names = fields.Array("stepper_axes");
    for (size_t k = 0; k < names.size(); ++k) {
      const std::string pointer = JsonPointerAppend(fields.PointerOf("stepper_axes"), k);
      if (!names[k].is_string()) throw InputError(file, pointer, "expected an axis name");
      const std::string name = names[k].get<std::string>();
      const int axis = program.AxisIndex(name);
      if (axis < 0) throw InputError(file, pointer, "no axis is named \"" + name + "\"");
      if (config.axes[axis].stepper) throw InputError(file, pointer, "axis \"" + name + "\" is listed twice");
      config.axes[axis].stepper = true;
    }
  }
  if (fields.Has("servo")) {
    const JsonFields servo(fields.Get("servo"), file, fields.PointerOf("servo"), kServoKeys);
    for (size_t i = 0; i < program.axes.size(); ++i) {
      ApplyServo(servo, program.axes[i].counts_per_unit, program.tick_hz, &config.axes[i].servo);
    }
  }
  if (fields.Has("stepper")) {
    const JsonFields stepper(fields.Get("stepper"), file, fields.PointerOf("stepper"), {"max_step_hz"});
    for (AxisPlant& plant : config.axes) ApplyStepper(stepper, &plant.stepper_settings);
  }
  if (fields.Has("axes")) {
    const nlohmann::json& axes = fields.Get("axes");
    if (!axes.is_object()) fields.Fail("axes", "expected an object keyed by axis name");
    for (const auto& item : axes.items()) {
      const std::string pointer = JsonPointerAppend(fields.PointerOf("axes"), item.key());
      const int axis = program.AxisIndex(item.key());
      if (axis < 0) throw InputError(file, pointer, "no axis is named \"" + item.key() + "\"");
      AxisPlant& plant = config.axes[axis];
      const JsonFields axis_fields(item.value(), file, pointer,
                                   plant.stepper ? kStepperAxisKeys : kServoAxisKeys);
      if (plant.stepper) {
        ApplyStepper(axis_fields, &plant.stepper_settings);
      } else {
        ApplyServo(axis_fields, program.axes[axis].counts_per_unit, program.tick_hz, &plant.servo);
      }
      if (axis_fields.Has("resonance"))
        plant.resonance = ParseResonance(axis_fields, program.tick_hz);
    }
  }
  return config;
}

}  // namespace glidepath::host
