// The machine a G-code program runs on: a scenario without moves, plus its "gcode" settings.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "glidepath/host/gcode/toolpath.h"
#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host {

struct Machine {
  Scenario scenario;       // tick_hz, tolerance, axes, sim, faults; no moves
  GcodeMachine gcode;      // what the reader needs
  double trigger_pulse_s = 0.05;  // M240's pulse (the motion rests that long)
};

// Reads a machine file: the scenario keys but "moves" (ParseMachineScenario), each axis named
// after its G-code letter (X Y Z A B C, case-insensitive, each once) with v_max and a_max, the
// linear axes (X Y Z) all in "mm" or all in "in", and an optional
// "gcode": {"blend": TOL, "start": [..], "pause_s": S, "trigger_pulse_s": P}: G64's default
// tolerance in machine units (default 0.01 mm or 0.0004 in), where the machine stands when the
// program starts (default 0 on every axis, within min/max), M0/M1's dwell (default 0) and M240's
// pulse (default 0.05 s). Throws InputError at the offending value.
Machine ParseMachine(const std::string& text, const std::string& file, std::optional<uint32_t> tick_hz);
Machine ReadMachineFile(const std::string& file, std::optional<uint32_t> tick_hz);

}  // namespace glidepath::host
