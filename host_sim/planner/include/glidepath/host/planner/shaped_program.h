// A planned program's reference as one timeline, and its shaped form under the axes' shapers.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "glidepath/host/planner/program.h"
#include "glidepath/host/shaping/shaped_reference.h"
#include "glidepath/host/shaping/shaper.h"

namespace glidepath::host {

// The program's moves on its tick timeline (each move's reference, start tick, ticks, dwell).
// The program must outlive the timeline.
ProgramTimeline TimelineOf(const Program& program);

// A program's shaped reference with what it is made of; movable (the parts keep their places).
struct ShapedProgram {
  std::unique_ptr<ProgramTimeline> timeline;
  std::unique_ptr<ShapedReference> reference;
  std::vector<AxisShapingFigures> figures;  // per axis: T_n, peak acceleration unshaped and shaped
};

// The shaped reference of an (unshaped) planned program: axis a convolved with shapers[a]'s
// impulses, unshaped where it is nullopt. Requires one entry per axis (std::invalid_argument).
// The program must outlive the result. This is what a shaper comparison evaluates: plan the
// scenario without shapers, then shape it with each candidate.
ShapedProgram ShapeProgram(const Program& program, const std::vector<std::optional<ShaperSpec>>& shapers);

// The axes' shapers as the scenario gives them (nullopt where an axis has none), and the scenario
// with them removed, which plans as it did before shapers existed.
std::vector<std::optional<ShaperSpec>> ShapersOf(const Scenario& scenario);
Scenario WithoutShapers(Scenario scenario);

// Until the plan format carries shaped motion, a scenario with a shaper on any axis is refused
// (InputError at /axes/N/shaper) rather than planned without it.
void RefuseShapedPlan(const Scenario& scenario);

}  // namespace glidepath::host
