// Greedy segment fitting of the shaped reference with the core's AxisCubic arithmetic.
#include "glidepath/host/shaping/shaped_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "glidepath/common/message_text.h"

namespace glidepath::host {

namespace {

int64_t ToRaw(double counts) {
  const double raw = std::round(counts * kQ32Scale);
  if (!(std::fabs(raw) < static_cast<double>(kMaxPositionRaw))) {
    throw std::range_error("shaped fit: the reference leaves the core's position range");
  }
  return static_cast<int64_t>(raw);
}

// The reference of one axis at every tick, in counts and counts per tick.
struct AxisSamples {
  std::vector<double> position;
  std::vector<double> velocity;
};

// The segment from `from` over ticks k0 .. k0 + n to the knot there, if every tick fits.
bool TryFit(const AxisSamples& s, PositionQ32_32 from, VelocityQ32_32 from_velocity, std::size_t k0, uint32_t n,
            double bound, ShapedAxisFit& fit) {
  const ShapedKnot knot{n, PositionQ32_32::FromRaw(ToRaw(s.position[k0 + n])),
                        VelocityQ32_32::FromRaw(ToRaw(s.velocity[k0 + n]))};
  const Result<AxisCubic> cubic = AxisCubic::FromHermite(from, from_velocity, knot.position, knot.velocity, n);
  if (!cubic.ok()) return false;
  double worst = 0, worst_unrounded = 0;
  ForwardDifferenceState state = cubic->StartState();
  for (uint32_t k = 1; k <= n; ++k) {
    state.Step();
    const double exact = static_cast<double>(state.position) / kQ32Scale;
    const double setpoint = static_cast<double>(cubic->SetpointAt(k).value());
    const double reference = s.position[k0 + k];
    worst = std::max(worst, std::fabs(setpoint - reference));
    worst_unrounded = std::max(worst_unrounded, std::fabs(exact - reference));
    if (worst > bound) return false;
  }
  fit.knots.push_back(knot);
  fit.segments.push_back(*cubic);
  fit.max_deviation_counts = std::max(fit.max_deviation_counts, worst);
  fit.max_unrounded_deviation_counts = std::max(fit.max_unrounded_deviation_counts, worst_unrounded);
  return true;
}

ShapedAxisFit FitAxis(const AxisSamples& s, double bound) {
  ShapedAxisFit fit;
  fit.start = PositionQ32_32::FromRaw(ToRaw(s.position[0]));
  fit.start_velocity = VelocityQ32_32::FromRaw(ToRaw(s.velocity[0]));
  const std::size_t last = s.position.size() - 1;
  PositionQ32_32 from = fit.start;
  VelocityQ32_32 from_velocity = fit.start_velocity;
  for (std::size_t k0 = 0; k0 < last;) {
    uint32_t n = static_cast<uint32_t>(std::min<std::size_t>(kMaxShapedSegmentTicks, last - k0));
    while (!TryFit(s, from, from_velocity, k0, n, bound, fit)) {
      if (n == 1) throw std::logic_error("shaped fit: a one-tick segment missed the reference");
      n /= 2;
    }
    from = fit.segments.back().end_position();
    from_velocity = fit.knots.back().velocity;
    k0 += n;
  }
  return fit;
}

}  // namespace

std::vector<ShapedAxisFit> FitShapedReference(const ShapedReference& reference,
                                              const std::vector<double>& counts_per_unit, double bound_counts) {
  const std::size_t axes = reference.timeline().axis_count();
  if (counts_per_unit.size() != axes || !(bound_counts >= 0.5)) {
    throw std::invalid_argument("FitShapedReference: one counts_per_unit per axis and a bound of at least 0.5");
  }
  const double per_tick = 1.0 / reference.timeline().tick_hz();
  std::vector<AxisSamples> samples(axes);
  for (uint64_t tick = 0; tick <= reference.last_tick(); ++tick) {
    const MotionState state = reference.AtTick(static_cast<double>(tick));
    for (std::size_t a = 0; a < axes; ++a) {
      samples[a].position.push_back(state.position[a] * counts_per_unit[a]);
      samples[a].velocity.push_back(state.velocity[a] * counts_per_unit[a] * per_tick);
    }
  }
  std::vector<ShapedAxisFit> fits;
  for (std::size_t a = 0; a < axes; ++a) fits.push_back(FitAxis(samples[a], bound_counts));
  return fits;
}

}  // namespace glidepath::host
