// Certify: one pass over every tick, the core's stream beside the reference.
#include "glidepath/host/certifier/certifier.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/stream.h"

namespace glidepath::host {

void Certify(Program& program, TickObserver* observer) {
  // The reference along the timeline: move m's tick j at tau = j / K (its tick 0 shared with the
  // tick before), then its dwell holding the end. Ticks come in order, so one cursor per move.
  std::size_t m = 0;
  std::unique_ptr<ReferenceCursor> cursor;
  ReferenceState state;
  const auto reference_at = [&](uint64_t tick, double* counts) {
    while (m + 1 < program.moves.size() && tick > program.moves[m + 1].start_tick) {
      ++m;
      cursor.reset();
    }
    const PlannedMove& move = program.moves[m];
    if (!cursor) {
      cursor = std::make_unique<ReferenceCursor>(*move.reference);
      state = cursor->Advance(0);
    }
    const uint64_t j = tick - move.start_tick;
    if (j > 0 && j <= move.ticks) state = cursor->Advance(static_cast<double>(j) / move.ticks);
    for (std::size_t a = 0; a < program.axis_count(); ++a) counts[a] = state.position[a] * program.counts_per_unit[a];
  };
  CertifyAgainst(program, reference_at, observer);
}

void CertifyAgainst(Program& program, const std::function<void(uint64_t, double*)>& reference_at,
                    TickObserver* observer) {
  Stream stream(program.blob, program.file + " (plan)");
  const uint32_t axes = stream.axis_count();
  if (axes != program.axis_count() || stream.last_tick() != program.last_tick) {
    throw std::logic_error("certify: the blob does not match the program");
  }
  Certification& c = program.certification;
  c = Certification{};
  c.bound_counts = 0.5 + program.tolerance_counts;
  for (PlannedMove& move : program.moves) move.max_deviation_counts = move.max_unrounded_deviation_counts = 0;
  Fnv1a64 hash;
  std::vector<AxisSetpoint> out;
  std::vector<double> exact(axes), reference(axes);
  TickView view;
  view.setpoints = &out;
  view.exact_counts = exact.data();
  view.reference_counts = reference.data();
  for (uint64_t tick = 0; tick <= program.last_tick; ++tick) {
    view.info = stream.Tick(out);
    view.tick = view.info.tick;
    reference_at(tick, reference.data());
    PlannedMove& move = program.moves.at(view.info.move);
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
  }
  c.stream_fnv1a64 = hash.Hex();
}

}  // namespace glidepath::host
