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

// The reference of one axis at every tick of a part (index 0 its first tick), in counts and
// counts per tick.
struct AxisSamples {
  std::vector<double> position;
  std::vector<double> velocity;
};

// Samples every axis over ticks first .. last, so that memory follows the part, not the program.
void SamplePart(const ShapedReference& reference, const std::vector<double>& counts_per_unit, const ShapedPart& part,
                std::vector<AxisSamples>& samples) {
  const double per_tick = 1.0 / reference.timeline().tick_hz();
  for (AxisSamples& axis : samples) {
    axis.position.clear();
    axis.velocity.clear();
  }
  for (uint64_t tick = part.first_tick; tick <= part.last_tick; ++tick) {
    const MotionState state = reference.AtTick(static_cast<double>(tick));
    for (std::size_t a = 0; a < samples.size(); ++a) {
      samples[a].position.push_back(state.position[a] * counts_per_unit[a]);
      samples[a].velocity.push_back(state.velocity[a] * counts_per_unit[a] * per_tick);
    }
  }
}

// One axis's candidate segment over ticks k0 .. k0 + n, and how far it strays.
struct Candidate {
  ShapedKnot knot;
  AxisCubic cubic;
  double worst = 0, worst_unrounded = 0;
};

// The segment from `from` to the knot at k0 + n, if every tick it covers is within the bound.
bool TryAxis(const AxisSamples& s, PositionQ32_32 from, VelocityQ32_32 from_velocity, std::size_t k0, uint32_t n,
             double bound, Candidate* out) {
  out->knot = {n, PositionQ32_32::FromRaw(ToRaw(s.position[k0 + n])), VelocityQ32_32::FromRaw(ToRaw(s.velocity[k0 + n]))};
  const Result<AxisCubic> cubic = AxisCubic::FromHermite(from, from_velocity, out->knot.position, out->knot.velocity, n);
  if (!cubic.ok()) return false;
  out->cubic = *cubic;
  out->worst = out->worst_unrounded = 0;
  ForwardDifferenceState state = cubic->StartState();
  for (uint32_t k = 1; k <= n; ++k) {
    state.Step();
    const double reference = s.position[k0 + k];
    const double setpoint = static_cast<double>(cubic->SetpointAt(k).value());
    out->worst = std::max(out->worst, std::fabs(setpoint - reference));
    out->worst_unrounded = std::max(out->worst_unrounded, std::fabs(static_cast<double>(state.position) / kQ32Scale - reference));
    if (out->worst > bound) return false;
  }
  return true;
}

void AppendRun(std::vector<PlanRun>& runs, uint32_t ticks) {
  if (!runs.empty() && runs.back().segment_ticks == ticks) {
    ++runs.back().count;
  } else {
    runs.push_back({ticks, 1});
  }
}

}  // namespace

ShapedFit FitShapedReference(const ShapedReference& reference, const std::vector<double>& counts_per_unit,
                             double bound_counts) {
  return FitShapedReference(reference, counts_per_unit, bound_counts, {ShapedPart{0, reference.last_tick()}});
}

ShapedFit FitShapedReference(const ShapedReference& reference, const std::vector<double>& counts_per_unit,
                             double bound_counts, const std::vector<ShapedPart>& parts) {
  const std::size_t axes = reference.timeline().axis_count();
  if (counts_per_unit.size() != axes || !(bound_counts >= 0.5)) {
    throw std::invalid_argument("FitShapedReference: one counts_per_unit per axis and a bound of at least 0.5");
  }
  for (std::size_t p = 0; p < parts.size(); ++p) {
    if (parts[p].last_tick <= parts[p].first_tick || parts[p].last_tick > reference.last_tick() ||
        (p > 0 && parts[p].first_tick < parts[p - 1].last_tick)) {
      throw std::invalid_argument("FitShapedReference: parts must be non-empty, in order and within the program");
    }
  }
  std::vector<AxisSamples> samples(axes);
  ShapedFit fit;
  fit.ticks = reference.last_tick();
  fit.axes.resize(axes);
  std::vector<Candidate> candidates(axes);
  for (const ShapedPart& part : parts) {
    SamplePart(reference, counts_per_unit, part, samples);
    if (&part == &parts.front()) {
      for (std::size_t a = 0; a < axes; ++a) {
        fit.axes[a].start = PositionQ32_32::FromRaw(ToRaw(samples[a].position[0]));
        fit.axes[a].start_velocity = VelocityQ32_32::FromRaw(ToRaw(samples[a].velocity[0]));
      }
    }
    ShapedPartFit part_fit;
    part_fit.first_segment = fit.axes[0].segments.size();
    const std::size_t ticks = static_cast<std::size_t>(part.last_tick - part.first_tick);
    for (std::size_t k0 = 0; k0 < ticks;) {
      uint32_t n = static_cast<uint32_t>(std::min<uint64_t>(kMaxShapedSegmentTicks, ticks - k0));
      for (;;) {
        bool fits = true;
        for (std::size_t a = 0; a < axes && fits; ++a) {
          const ShapedAxisFit& axis = fit.axes[a];
          const PositionQ32_32 from = axis.segments.empty() ? axis.start : axis.segments.back().end_position();
          const VelocityQ32_32 from_velocity = axis.knots.empty() ? axis.start_velocity : axis.knots.back().velocity;
          fits = TryAxis(samples[a], from, from_velocity, k0, n, bound_counts, &candidates[a]);
        }
        if (fits) break;
        if (n == 1) throw std::logic_error("shaped fit: a one-tick segment missed the reference");
        n /= 2;
      }
      for (std::size_t a = 0; a < axes; ++a) {
        ShapedAxisFit& axis = fit.axes[a];
        axis.knots.push_back(candidates[a].knot);
        axis.segments.push_back(candidates[a].cubic);
        axis.max_deviation_counts = std::max(axis.max_deviation_counts, candidates[a].worst);
        axis.max_unrounded_deviation_counts = std::max(axis.max_unrounded_deviation_counts, candidates[a].worst_unrounded);
      }
      AppendRun(fit.runs, n);
      AppendRun(part_fit.runs, n);
      k0 += n;
    }
    part_fit.segment_count = fit.axes[0].segments.size() - part_fit.first_segment;
    fit.parts.push_back(std::move(part_fit));
  }
  return fit;
}

}  // namespace glidepath::host
