// The shaping pass: a planned program's moves become segments moves fitted to its shaped reference.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"
#include "glidepath/host/certifier/certifier.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/shaped_program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/shaping/shaped_fit.h"

namespace glidepath::host {

namespace {

// The limits' relative slack, as the unshaped planner's; j_max's, as the jerk-limited profile's.
constexpr double kSlack = 1e-9;
constexpr double kJerkSlack = 1e-3;

// Where shaped move m lies: its motion over ticks first_tick .. first_tick + ticks, then its dwell.
struct ShapedSlice {
  uint64_t first_tick = 0;
  uint32_t ticks = 0;
  uint32_t dwell_ticks = 0;
};

std::string DwellPointer(const PlannedMove& move) { return "/moves/" + std::to_string(move.last_index) + "/dwell_s"; }

// Each move's motion extended by settle_ticks into its dwell (all of it, and into the next move's
// time, when the dwell is shorter); the last move's extension lengthens the program.
std::vector<ShapedSlice> SliceProgram(const Program& program, uint64_t settle_ticks) {
  std::vector<ShapedSlice> slices;
  for (std::size_t m = 0; m < program.moves.size(); ++m) {
    const PlannedMove& move = program.moves[m];
    const bool last = m + 1 == program.moves.size();
    const uint64_t extension = last ? settle_ticks : std::min<uint64_t>(settle_ticks, move.dwell_ticks);
    ShapedSlice slice;
    slice.first_tick = move.start_tick;
    if (move.ticks + extension > kMaxPlanTicks) {
      throw InputError(program.file, move.pointer, "the shaped move would last more ticks than a plan may hold");
    }
    slice.ticks = static_cast<uint32_t>(move.ticks + extension);
    slice.dwell_ticks = last ? move.dwell_ticks : static_cast<uint32_t>(move.dwell_ticks - extension);
    if (move.trigger_ticks > slice.dwell_ticks) {
      throw InputError(program.file, DwellPointer(move),
                       "the shaped motion settles " + std::to_string(settle_ticks) + " ticks after the move ends, so the "
                       "dwell (" + std::to_string(move.dwell_ticks) + " ticks) leaves " + std::to_string(slice.dwell_ticks) +
                       " ticks at rest, fewer than the trigger pulse's " + std::to_string(move.trigger_ticks));
    }
    slices.push_back(slice);
  }
  return slices;
}

[[noreturn]] void ShapedViolation(const Program& program, const PlannedMove& move, std::size_t axis, uint64_t tick,
                                  const char* quantity, double value, double limit, const std::string& unit) {
  const AxisSpec& spec = program.axes[axis];
  throw InputError(program.file, move.pointer + (std::string(quantity) == "position" ? "/path" : "/profile"),
                   "move " + std::to_string(move.index) + ", axis \"" + spec.name + "\": the shaped reference's " +
                       quantity + " " + MessageNumber(value) + " " + spec.unit + unit + " at t = " +
                       MessageNumber(static_cast<double>(tick) / program.tick_hz) + " s exceeds its limit " +
                       MessageNumber(limit) + " " + spec.unit + unit);
}

// Every tick of the shaped reference against the axis limits, each tick's figures counted toward
// its move (the move's own maxima then describe the shaped motion). A velocity change between two
// ticks counts as an acceleration within one tick, as the unshaped check counts steps.
void CheckShapedLimits(Program& program, const ShapedReference& reference, const std::vector<ShapedSlice>& slices) {
  const std::size_t axes = program.axis_count();
  const double hz = program.tick_hz;
  std::vector<bool> jerk_limited(axes, false);
  for (std::size_t a = 0; a < axes; ++a) {
    const std::optional<double>& j_max = program.axes[a].j_max;
    if (!j_max) continue;
    double unshaped = 0;
    for (const PlannedMove& move : program.moves) unshaped = std::max(unshaped, move.max_jerk.at(a));
    jerk_limited[a] = unshaped <= *j_max * (1 + kJerkSlack);
  }
  for (PlannedMove& move : program.moves) {
    move.max_velocity.assign(axes, 0.0);
    move.max_acceleration.assign(axes, 0.0);
    move.max_jerk.assign(axes, 0.0);
  }
  MotionState before = reference.AtTick(0);
  std::size_t m = 0;
  for (uint64_t tick = 0; tick <= reference.last_tick(); ++tick) {
    while (m + 1 < slices.size() && tick > slices[m + 1].first_tick) ++m;
    PlannedMove& move = program.moves[m];
    const MotionState now = reference.AtTick(static_cast<double>(tick));
    for (std::size_t a = 0; a < axes; ++a) {
      const AxisSpec& spec = program.axes[a];
      const double p = now.position[a], v = std::fabs(now.velocity[a]);
      const double accel = std::max(std::fabs(now.acceleration[a]), std::fabs(now.velocity[a] - before.velocity[a]) * hz);
      const double jerk = tick > 0 ? std::fabs(now.acceleration[a] - before.acceleration[a]) * hz : 0.0;
      move.max_velocity[a] = std::max(move.max_velocity[a], v);
      move.max_acceleration[a] = std::max(move.max_acceleration[a], accel);
      move.max_jerk[a] = std::max(move.max_jerk[a], jerk);
      const double scale = std::max(1.0, std::fabs(p));
      if (spec.min && p < *spec.min - kSlack * scale) ShapedViolation(program, move, a, tick, "position", p, *spec.min, "");
      if (spec.max && p > *spec.max + kSlack * scale) ShapedViolation(program, move, a, tick, "position", p, *spec.max, "");
      if (spec.v_max && v > *spec.v_max * (1 + kSlack)) ShapedViolation(program, move, a, tick, "velocity", v, *spec.v_max, "/s");
      if (spec.a_max && accel > *spec.a_max * (1 + kSlack)) {
        ShapedViolation(program, move, a, tick, "acceleration", accel, *spec.a_max, "/s^2");
      }
      if (jerk_limited[a] && jerk > *spec.j_max * (1 + kJerkSlack)) {
        ShapedViolation(program, move, a, tick, "jerk", jerk, *spec.j_max, "/s^3");
      }
    }
    before = now;
  }
}

// Part p's knots as the record carries them: each axis's start, then each segment's end.
std::vector<PlanKnot> PartKnots(const ShapedFit& fit, std::size_t p) {
  const ShapedPartFit& part = fit.parts[p];
  std::vector<PlanKnot> knots;
  for (const ShapedAxisFit& axis : fit.axes) {
    if (part.first_segment == 0) {
      knots.push_back({axis.start, axis.start_velocity});
    } else {
      const ShapedKnot& previous = axis.knots[part.first_segment - 1];
      knots.push_back({previous.position, previous.velocity});
    }
  }
  for (std::size_t i = part.first_segment; i < part.first_segment + part.segment_count; ++i) {
    for (const ShapedAxisFit& axis : fit.axes) knots.push_back({axis.knots[i].position, axis.knots[i].velocity});
  }
  return knots;
}

}  // namespace

void ShapePlannedProgram(Program& program, const std::vector<std::optional<ShaperSpec>>& shapers,
                         TickObserver* observer) {
  const ShapedProgram shaped = ShapeProgram(program, shapers);
  const ShapedReference& reference = *shaped.reference;
  const std::vector<ShapedSlice> slices = SliceProgram(program, reference.last_tick() - program.last_tick);
  CheckShapedLimits(program, reference, slices);

  std::vector<ShapedPart> parts;
  for (const ShapedSlice& slice : slices) parts.push_back({slice.first_tick, slice.first_tick + slice.ticks});
  const double bound = 0.5 + program.tolerance_counts;
  ShapedFit fit;
  try {
    fit = FitShapedReference(reference, program.counts_per_unit, bound, parts);
  } catch (const std::range_error& e) {
    throw InputError(program.file, "", std::string("cannot fit the shaped plan: ") + e.what());
  }

  // The plan's axis records are the unshaped plan's: decode them from its blob, unchanged.
  PlanContents contents;
  contents.tick_hz = program.tick_hz;
  {
    Stream plain(program.blob, program.file + " (plan)");
    for (uint32_t a = 0; a < plain.axis_count(); ++a) contents.axes.push_back(plain.runner().axis(a));
  }
  for (std::size_t m = 0; m < program.moves.size(); ++m) {
    PlannedMove& move = program.moves[m];
    move.ticks = slices[m].ticks;
    move.dwell_ticks = slices[m].dwell_ticks;
    move.runs = fit.parts[m].runs;
    move.segments = fit.parts[m].segment_count;
    EncodedMove encoded;
    encoded.ticks = move.ticks;
    encoded.dwell_ticks = move.dwell_ticks;
    encoded.trigger_ticks = move.trigger_ticks;
    encoded.runs = move.runs;
    encoded.knots = PartKnots(fit, m);
    contents.moves.push_back(std::move(encoded));
  }
  program.last_tick = reference.last_tick();
  program.blob = EncodePlan(contents);
  program.plan_bytes = program.blob.size();
  program.shaping = shaped.figures;

  CertifyAgainst(
      program,
      [&](uint64_t tick, double* counts) {
        const Point position = reference.PositionAtTick(static_cast<double>(tick));
        for (std::size_t a = 0; a < program.axis_count(); ++a) counts[a] = position[a] * program.counts_per_unit[a];
      },
      observer);
  RequireCertified(program, "shaped reference");
}

Program PlanWithShapers(const Scenario& scenario, const std::vector<std::optional<ShaperSpec>>& shapers,
                        const PlanOptions& options) {
  if (shapers.size() != scenario.axes.size()) throw std::invalid_argument("PlanWithShapers: one shaper entry per axis");
  PlanOptions plain_options = options;
  plain_options.observer = nullptr;  // the shaped certification is the run that outputs ride on
  // Shaping convolves the whole program: its moves and blob are held (see PlanOptions).
  plain_options.plan_sink = nullptr;
  plain_options.on_move = nullptr;
  plain_options.keep_moves = true;
  Program program = PlanScenario(WithoutShapers(scenario), plain_options);
  bool any = false;
  for (std::size_t a = 0; a < shapers.size(); ++a) {
    program.axes[a].shaper = shapers[a];
    any = any || shapers[a].has_value();
  }
  if (!any) {
    if (options.observer != nullptr) Certify(program, options.observer);
    return program;
  }
  ShapePlannedProgram(program, shapers, options.observer);
  return program;
}

}  // namespace glidepath::host
