// plot.svg: a run at a glance: position, velocity and acceleration per axis, and the path.
#pragma once

#include <string>

#include "glidepath/host/output/plot_recorder.h"
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/simulation.h"

namespace glidepath::host {

// Hand-written SVG 1.1 (no scripts, no external resources): one row per axis with position,
// velocity and acceleration against time (setpoint solid, motor dashed, in the axis's units);
// dwells, underruns and the stop as shaded bands, faults as red lines, trigger pulses as green
// marks; below, the path in the plane of the first two axes and the run's figures in text.
std::string RenderPlotSvg(const std::string& title, const SimProgram& program,
                          const PlantConfig& plants, const SimReport& report,
                          const PlotRecorder& recorder);

}  // namespace glidepath::host
