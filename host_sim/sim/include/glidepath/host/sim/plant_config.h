// PlantConfig: the scenario's "sim" object, the fake devices' settings per axis.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/host/fakes/fake_stepper.h"
#include "glidepath/host/fakes/servo_plant.h"
#include "glidepath/host/fakes/spring_load.h"
#include "glidepath/host/sim/sim_program.h"

namespace glidepath::host {

// One axis's plant, in counts (steps for a stepper) and seconds.
struct AxisPlant {
  bool stepper = false;
  ServoSettings servo;      // for a servo axis
  StepperSettings stepper_settings;  // for a stepper axis
  std::optional<ResonanceSettings> resonance;  // a load on a spring on the carriage (either kind)
};

struct PlantConfig {
  std::vector<AxisPlant> axes;  // one per program axis, in axis order
};

// Reads the scenario's optional "sim" object (nullptr when absent: every axis a servo with the
// defaults). Format, every key optional, quantities in the axis's units:
//   {"servo": {"natural_hz": 25, "damping": 0.7, "v_limit": U/s, "a_limit": U/s^2,
//              "following_error_limit": U},
//    "stepper": {"max_step_hz": 100000},
//    "stepper_axes": ["NAME", ...],
//    "axes": {"NAME": {any key of "servo" or "stepper", for that axis alone,
//                      "resonance": {"freq_hz": F, "damping": Z}}}}
// A resonance's freq_hz lies in [kMinResonanceHz, MaxResonanceHz(tick_hz)], its damping
// (default 0.1) in [0, 1).
// Throws InputError naming the file and the offending value's JSON pointer (under /sim).
PlantConfig ParsePlantConfig(const nlohmann::json* sim, const std::string& file,
                             const SimProgram& program);

}  // namespace glidepath::host
