// `glidepath shaper`: every input shaper tried on one axis at its resonance, in simulation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace glidepath::host::cli {

struct ShaperArgs {
  std::string scenario;
  std::string machine;  // --machine, for a G-code program
  std::string axis;     // --axis NAME: the axis whose shaper is chosen
  std::optional<uint32_t> tick_hz;
  bool json = false;  // --json: the table as JSON, for tools
};

// Plans and simulates the scenario once unshaped and once per shaper type on the axis (tuned to
// its sim resonance; the other axes keep their own shapers) and prints, per row, the residual
// vibration, the duration added and the peak acceleration. A candidate the planner refuses (a
// dwell too short for its T_n) is a row saying why. Throws InputError for bad input: an unknown
// axis, an axis without a resonance, or a scenario that does not plan unshaped. Returns 0.
int RunShaper(const ShaperArgs& args);

}  // namespace glidepath::host::cli
