// The planned program as a timeline for host_sim/shaping, and its shaped reference.
#include "glidepath/host/planner/shaped_program.h"

#include <stdexcept>


namespace glidepath::host {

ProgramTimeline TimelineOf(const Program& program) {
  std::vector<TimelineMove> moves;
  moves.reserve(program.moves.size());
  for (const PlannedMove& move : program.moves) {
    moves.push_back({move.reference.get(), move.start_tick, move.ticks, move.dwell_ticks});
  }
  return ProgramTimeline(program.tick_hz, program.axis_count(), std::move(moves));
}

ShapedProgram ShapeProgram(const Program& program, const std::vector<std::optional<ShaperSpec>>& shapers) {
  if (shapers.size() != program.axis_count()) throw std::invalid_argument("ShapeProgram: one shaper entry per axis");
  std::vector<std::optional<Shaper>> impulses;
  for (const std::optional<ShaperSpec>& spec : shapers) {
    impulses.push_back(spec ? std::optional<Shaper>(MakeShaper(*spec)) : std::nullopt);
  }
  ShapedProgram shaped;
  shaped.timeline = std::make_unique<ProgramTimeline>(TimelineOf(program));
  shaped.reference = std::make_unique<ShapedReference>(*shaped.timeline, std::move(impulses));
  shaped.figures = MeasureShaping(*shaped.reference);
  return shaped;
}

std::vector<std::optional<ShaperSpec>> ShapersOf(const Scenario& scenario) {
  std::vector<std::optional<ShaperSpec>> shapers;
  for (const AxisSpec& axis : scenario.axes) shapers.push_back(axis.shaper);
  return shapers;
}

Scenario WithoutShapers(Scenario scenario) {
  for (AxisSpec& axis : scenario.axes) axis.shaper.reset();
  return scenario;
}

}  // namespace glidepath::host
