// SimFigureLines: a run's figures as lines of text, the same in plot.svg and on the terminal.
#pragma once

#include <string>
#include <vector>

#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/simulation.h"

namespace glidepath::host {

// The axis's unit as the outputs print it ("units" when the scenario gave none).
std::string AxisUnitName(const SimAxis& axis);

// Per axis its drive's figures (a servo's settings and largest following error, a stepper's
// steps), the trigger pulses and underrun ticks, and the stop with each axis's v^2/2a.
std::vector<std::string> SimFigureLines(const SimProgram& program, const PlantConfig& plants, const SimReport& report);

}  // namespace glidepath::host
