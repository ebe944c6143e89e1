// The shaped reference fitted with the core's own Hermite segments, every tick within the bound.
#pragma once

#include <cstdint>
#include <vector>

#include "glidepath/base/fixed.h"
#include "glidepath/host/shaping/shaped_reference.h"
#include "glidepath/plan/plan_format.h"
#include "glidepath/segment/axis_cubic.h"

namespace glidepath::host {

// The longest fitted segment, in ticks: AxisCubic's quantization stays below 1.3e-4 counts.
inline constexpr uint32_t kMaxShapedSegmentTicks = 512;

// One knot: where a segment ends (the position and velocity the next segment starts from).
struct ShapedKnot {
  uint32_t ticks = 0;             // the segment's length, >= 1
  PositionQ32_32 position;        // the shaped reference at the knot, counts (raw Q32.32)
  VelocityQ32_32 velocity;        // counts per tick
};

// One axis over the whole shaped program: the start, the knots, and the segments they make, each
// AxisCubic::FromHermite from the previous segment's exact end_position() (as the core's
// SegmentPlanner chains them) to the next knot.
struct ShapedAxisFit {
  PositionQ32_32 start;
  VelocityQ32_32 start_velocity;
  std::vector<ShapedKnot> knots;
  std::vector<AxisCubic> segments;
  double max_deviation_counts = 0;            // the rounded setpoints against the reference
  double max_unrounded_deviation_counts = 0;  // the segments' exact positions against it
};

// A stretch of ticks fitted with segments: first_tick .. last_tick (> first_tick). Between two
// parts the reference must be at rest: the core holds the last segment's end there.
struct ShapedPart {
  uint64_t first_tick = 0;
  uint64_t last_tick = 0;
};

// One part's share of the fit: its runs, and which of every axis's knots and segments are its.
struct ShapedPartFit {
  std::vector<PlanRun> runs;  // sum of segment_ticks x count == last_tick - first_tick
  std::size_t first_segment = 0;
  std::size_t segment_count = 0;
};

// The whole shaped program as the core runs it: segments of the same length on every axis (the
// core's Segment), their lengths as the plan's runs, and each axis's knots and cubics.
struct ShapedFit {
  std::vector<PlanRun> runs;  // every part's, one after the other
  uint64_t ticks = 0;         // the shaped program's last tick
  std::vector<ShapedAxisFit> axes;
  std::vector<ShapedPartFit> parts;
};

// Fits every axis of `reference` over ticks 0 .. last_tick() (counts = units x counts_per_unit[a]):
// from each knot, the longest segment (kMaxShapedSegmentTicks, halved until it fits) whose rounded
// setpoints are within bound_counts (0.5 + tolerance) of the reference at every tick it covers on
// every axis. A one-tick segment always fits (its end is the reference to 2^-32 counts), so the
// fit cannot fail for a reference within the count range.
// Throws std::invalid_argument for a counts_per_unit list of the wrong size or a bound below 0.5,
// std::range_error where the reference leaves the core's position range.
ShapedFit FitShapedReference(const ShapedReference& reference, const std::vector<double>& counts_per_unit,
                             double bound_counts);

// The same over `parts` only (in tick order, not overlapping, within 0 .. last_tick()): each part
// starts from where the previous one's last segment ended, with its last knot's velocity, so the
// ticks between parts must be where the reference is at rest (the core holds them). Also throws
// std::invalid_argument for parts out of order or empty.
ShapedFit FitShapedReference(const ShapedReference& reference, const std::vector<double>& counts_per_unit,
                             double bound_counts, const std::vector<ShapedPart>& parts);

}  // namespace glidepath::host
