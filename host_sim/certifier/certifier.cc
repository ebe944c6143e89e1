// Certify: one pass over every tick, the core's stream beside the reference.
#include "glidepath/host/certifier/certifier.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/stream.h"

namespace glidepath::host {

void Certify(Program& program, TickObserver* observer) {
  Stream stream(program.blob, program.file + " (plan)");
  const uint32_t axes = stream.axis_count();
  if (axes != program.axis_count() || stream.last_tick() != program.last_tick) {
    throw std::logic_error("certify: the blob does not match the program");
  }
  Certification& c = program.certification;
  c = Certification{};
  c.bound_counts = 0.5 + program.tolerance_counts;
  Fnv1a64 hash;
  std::vector<AxisSetpoint> out;
  std::vector<double> exact(axes), reference(axes);
  TickView view;
  view.setpoints = &out;
  view.exact_counts = exact.data();
  view.reference_counts = reference.data();

  auto emit = [&](PlannedMove& move) {
    view.info = stream.Tick(out);
    view.tick = view.info.tick;
    for (uint32_t a = 0; a < axes; ++a) {
      exact[a] = stream.ExactPosition(a);
      hash.UpdateInt32(out[a].position);
      const double deviation = std::fabs(out[a].position - reference[a]);
      const double unrounded = std::fabs(exact[a] - reference[a]);
      move.max_deviation_counts = std::max(move.max_deviation_counts, deviation);
      move.max_unrounded_deviation_counts = std::max(move.max_unrounded_deviation_counts, unrounded);
      c.max_unrounded_deviation_counts = std::max(c.max_unrounded_deviation_counts, unrounded);
      if (deviation > c.max_deviation_counts) {
        c.max_deviation_counts = deviation;
        c.worst_tick = view.tick;
        c.worst_axis = a;
      }
    }
    ++c.ticks;
    if (observer != nullptr) observer->OnTick(view);
  };

  for (PlannedMove& move : program.moves) {
    move.max_deviation_counts = 0;
    move.max_unrounded_deviation_counts = 0;
    ReferenceCursor cursor(*move.reference);
    for (uint32_t j = 0; j <= move.ticks; ++j) {
      const ReferenceState state = cursor.Advance(static_cast<double>(j) / move.ticks);
      if (j == 0 && move.index > 0) continue;  // shared with the tick before
      for (uint32_t a = 0; a < axes; ++a) reference[a] = state.position[a] * program.counts_per_unit[a];
      emit(move);
    }
    // The dwell holds the end exactly (the reference at tau = 1 is still in `reference`).
    for (uint32_t d = 0; d < move.dwell_ticks; ++d) emit(move);
  }
  c.stream_fnv1a64 = hash.Hex();
}

}  // namespace glidepath::host
