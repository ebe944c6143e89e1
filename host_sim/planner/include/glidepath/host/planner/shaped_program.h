// A planned program's reference as one timeline, and its shaped form under the axes' shapers.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "glidepath/host/certifier/certifier.h"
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

// Turns an unshaped planned and certified program into its shaped form under `shapers` (one entry
// per axis, nullopt for an unshaped axis), in place. Move boundaries: planned move m becomes one
// segments move over the same start tick, its motion extended by c = ceil(max T_n x tick_hz)
// ticks into its dwell (into the next move's time when the dwell is shorter, the dwell then 0;
// the last move's c ticks lengthen the program), so that its dwell, and the trigger pulse at the
// dwell's start, come when every shaped axis is at rest. Each move's ticks are fitted with the
// core's Hermite segments (FitShapedReference, within 0.5 + tolerance_counts); the axis limits
// (position range, v_max, a_max with velocity steps within a tick, and j_max x 1.001 on an axis
// whose unshaped program keeps it) are checked at every tick of the shaped reference; the blob
// is re-encoded and certified tick by tick against the shaped reference. Fills program.shaping
// and every move's ticks, dwell, runs, maxima and deviations. Throws InputError for a trigger
// pulse that does not fit the dwell left after c (at the move's dwell_s), a limit the shaped
// reference breaks, or a plan that cannot be certified.
void ShapePlannedProgram(Program& program, const std::vector<std::optional<ShaperSpec>>& shapers,
                         TickObserver* observer);

// Plans `scenario` with the given shaper per axis instead of its own (one entry per axis,
// nullopt: unshaped): the scenario planned without shapers (PlanScenario), then
// ShapePlannedProgram. What `glidepath plan` does for a scenario with shapers, and what a shaper
// comparison calls once per candidate. Throws InputError as PlanScenario does, and
// std::invalid_argument for a list of the wrong size.
Program PlanWithShapers(const Scenario& scenario, const std::vector<std::optional<ShaperSpec>>& shapers,
                        const PlanOptions& options = {});

}  // namespace glidepath::host
