// PlanScenario: scenario -> reference, limits and fit, core records, segment runs, blob, certificate.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "glidepath/host/arclength/compact_table.h"
#include "glidepath/host/certifier/certifier.h"
#include "glidepath/host/planner/move_pass.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/profiles/build_profile.h"
#include "glidepath/host/profiles/encode_profile.h"
#include "glidepath/host/scenario/timing.h"
#include "glidepath/drivers/input_error.h"
#include "glidepath/plan/plan_reader.h"

namespace glidepath::host {

double PlannedMove::duration_s() const {
  return reference ? reference->duration_s() : 0.0;
}

namespace {

constexpr double kRawPerCount = 4294967296.0;
// The table's share of the tolerance at first, and how often it may be tightened (x 1/4 each).
constexpr double kTableShare = 0.3;
constexpr int kTableRefinements = 5;
// How often a "fit" move may be lengthened after the estimate, by 1% or more each time.
constexpr int kFitRetries = 100;

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

int32_t ToCountsLimit(const std::optional<double>& units, double counts_per_unit, int32_t unlimited) {
  if (!units) return unlimited;
  const double counts = std::round(*units * counts_per_unit);
  return static_cast<int32_t>(std::clamp(counts, static_cast<double>(INT32_MIN), static_cast<double>(INT32_MAX)));
}

std::vector<PlanAxis> PlanAxes(const Program& program) {
  std::vector<PlanAxis> axes;
  const double hz = program.tick_hz;
  for (std::size_t a = 0; a < program.axis_count(); ++a) {
    const AxisSpec& spec = program.axes[a];
    const double k = program.counts_per_unit[a];
    PlanAxis axis;
    axis.min_counts = ToCountsLimit(spec.min, k, INT32_MIN);
    axis.max_counts = ToCountsLimit(spec.max, k, INT32_MAX);
    if (spec.v_max) axis.v_max = VelocityQ32_32::FromRaw(static_cast<int64_t>(std::llround(*spec.v_max * k / hz * kRawPerCount)));
    if (spec.a_max) {
      axis.a_max = AccelQ32_32::FromRaw(static_cast<int64_t>(std::llround(*spec.a_max * k / (hz * hz) * kRawPerCount)));
    }
    axes.push_back(axis);
  }
  return axes;
}

EncodedMove Encode(const PlannedMove& move) {
  EncodedMove e;
  e.ticks = move.ticks;
  e.dwell_ticks = move.dwell_ticks;
  e.trigger_ticks = move.trigger_ticks;
  e.piece_count = move.curve.desc.piece_count;
  e.curve = move.curve.coeffs;
  e.spans = move.compact.spans;
  e.entries = move.compact.entries;
  e.profile_type = static_cast<ProfileType>(move.profile_desc.type);
  e.profile_pieces.assign(move.profile_desc.pieces, move.profile_desc.pieces + move.profile_desc.piece_count);
  e.runs = move.runs;
  if (e.runs.empty()) {
    // Before segmentation: any valid cut, so that the move can be decoded for the sampler.
    const uint32_t whole = move.ticks / kMaxSegmentTicks, rest = move.ticks % kMaxSegmentTicks;
    if (whole > 0) e.runs.push_back(PlanRun{kMaxSegmentTicks, whole});
    if (rest > 0) e.runs.push_back(PlanRun{rest, 1});
  }
  return e;
}

// The host's decoding buffer, for the sampler during segmentation.
using HostMoveBuffer = MoveBuffer<kHostMaxPieces, kHostMaxSpans, kHostMaxEntries>;

class Planner {
 public:
  Planner(const Scenario& scenario, const PlanOptions& options) : scenario_(scenario), observer_(options.observer) {
    program_.file = scenario.file;
    program_.tick_hz = options.tick_hz.value_or(scenario.tick_hz);
    program_.tolerance_counts = scenario.tolerance_counts;
    program_.axes = scenario.axes;
    for (const AxisSpec& axis : scenario.axes) program_.counts_per_unit.push_back(axis.counts_per_unit);
    buffer_.reset(new HostMoveBuffer);  // default-initialized: see Stream
  }

  Program Run() {
    const uint32_t axes = static_cast<uint32_t>(program_.axis_count());
    for (std::size_t i = 0; i < scenario_.moves.size(); ++i) {
      PlannedMove move = Prepare(i);
      move.start_tick = next_start_;
      const bool last = i + 1 == scenario_.moves.size();
      const bool rest_after = last || move.dwell_ticks > 0;
      Segment(move, rest_after);
      next_start_ += uint64_t{move.ticks} + move.dwell_ticks;
      for (uint32_t a = 0; a < axes; ++a) velocity_before_[a] = rest_after ? 0.0 : velocity_end_[a];
      program_.moves.push_back(std::move(move));
    }
    program_.last_tick = next_start_;
    PlanContents contents;
    contents.tick_hz = program_.tick_hz;
    contents.axes = PlanAxes(program_);
    for (const PlannedMove& move : program_.moves) contents.moves.push_back(Encode(move));
    program_.blob = EncodePlan(contents);

    Certify(program_, observer_);
    const Certification& c = program_.certification;
    if (!(c.max_deviation_counts <= c.bound_counts)) {
      throw InputError(program_.file, "", "cannot certify the plan: at tick " + std::to_string(c.worst_tick) +
                                              " axis \"" + program_.axes[c.worst_axis].name + "\" is " +
                                              Number(c.max_deviation_counts) + " counts from the reference (bound " +
                                              Number(c.bound_counts) + ")");
    }
    return std::move(program_);
  }

 private:
  [[noreturn]] void Fail(const std::string& pointer, const std::string& message) const {
    throw InputError(program_.file, pointer, message);
  }

  // Reference, timing and core records of move i, before segmentation.
  PlannedMove Prepare(std::size_t i) {
    const MoveSpec& spec = scenario_.moves[i];
    PlannedMove move;
    move.index = i;
    move.pointer = spec.pointer;
    move.path = std::make_unique<Path>(*spec.path);
    if (move.path->piece_count() > kHostMaxPieces) {
      Fail(spec.pointer + "/path", "has " + std::to_string(move.path->piece_count()) + " pieces; a move holds at most " +
                                       std::to_string(kHostMaxPieces));
    }
    move.table = std::make_unique<ArcLengthTable>(*move.path);
    const double length = move.table->length();
    try {
      move.profile = std::make_unique<Profile>(BuildProfile(spec.profile, length));
    } catch (const std::invalid_argument& e) {
      Fail(spec.pointer + "/profile", e.what());
    }
    move.profile_type = spec.profile.type;
    move.fit = spec.profile.fit;
    const bool computed = spec.profile.type == ProfileType::kTrapezoid || spec.profile.type == ProfileType::kScurve;
    move.requested_duration_s = computed ? move.profile->duration_s() : spec.profile.duration_s;
    const uint32_t hz = program_.tick_hz;
    move.ticks = MoveTicks(move.requested_duration_s, hz, computed ? DurationKind::kComputed : DurationKind::kGiven,
                           program_.file, spec.pointer + "/profile");
    move.dwell_ticks = DwellTicks(spec.dwell_s, hz, program_.file, spec.pointer + "/dwell_s");
    if (spec.trigger_pulse_s) {
      move.trigger_ticks = PulseTicks(*spec.trigger_pulse_s, hz, program_.file, spec.pointer + "/trigger_pulse_s");
      if (move.trigger_ticks > move.dwell_ticks) {
        Fail(spec.pointer + "/trigger_pulse_s", "the trigger pulse (" + std::to_string(move.trigger_ticks) +
                                                    " ticks) is longer than the dwell (" +
                                                    std::to_string(move.dwell_ticks) + " ticks): the camera would fire while moving");
      }
    }
    try {
      move.curve = ToCoreCurve(*move.path, program_.counts_per_unit);
    } catch (const std::exception& e) {
      Fail(spec.pointer + "/path", std::string("does not fit the core's count range: ") + e.what());
    }
    SnapStart(move);
    move.profile_desc = EncodeProfile(*move.profile);
    SetTicks(move, move.ticks);
    return move;
  }

  // The curve must start exactly where the previous move's curve ends (in Q40.24): shift the
  // first piece's start onto it, its cubic term absorbing the change so that its end stays.
  void SnapStart(PlannedMove& move) {
    if (!previous_end_.empty()) {
      const uint32_t axes = move.curve.desc.axis_count;
      for (uint32_t a = 0; a < axes; ++a) {
        CurveCoeffs& c = move.curve.coeffs[a];
        const int64_t shift = previous_end_[a] - c.d;
        c.d += shift;
        c.a -= shift;
      }
    }
    previous_end_.clear();
    const uint32_t axes = move.curve.desc.axis_count;
    const std::size_t last = move.curve.coeffs.size() - axes;
    for (uint32_t a = 0; a < axes; ++a) {
      const CurveCoeffs& c = move.curve.coeffs[last + a];
      previous_end_.push_back(c.a + c.b + c.c + c.d);
    }
  }

  void SetTicks(PlannedMove& move, uint32_t ticks) {
    move.ticks = ticks;
    move.reference = std::make_unique<ReferenceMove>(*move.path, *move.table, *move.profile,
                                                     static_cast<double>(ticks) / program_.tick_hz);
  }

  void BuildTable(PlannedMove& move) {
    CompactTableOptions options;
    options.tolerance_counts = move.table_tolerance_counts;
    try {
      move.compact = BuildCompactArcTable(*move.table, move.curve, program_.counts_per_unit, options);
    } catch (const std::exception& e) {
      Fail(move.pointer + "/path", std::string("cannot tabulate its arc length for the core: ") + e.what());
    }
    if (move.compact.spans.size() > kHostMaxSpans || move.compact.entries.size() > kHostMaxEntries) {
      Fail(move.pointer + "/path", "its arc-length table needs " + std::to_string(move.compact.entries.size()) +
                                       " entries, more than the runtime holds (" + std::to_string(kHostMaxEntries) + ")");
    }
  }

  // Decodes the move as the core would, for the sampler.
  const MoveStorage& Decode(const PlannedMove& move) {
    PlanContents one;
    one.tick_hz = program_.tick_hz;
    one.axes = PlanAxes(program_);
    EncodedMove encoded = Encode(move);
    encoded.runs.clear();
    PlannedMove bare;
    bare.ticks = move.ticks;
    encoded.runs = Encode(bare).runs;
    one.moves.push_back(std::move(encoded));
    decode_blob_ = EncodePlan(one);
    PlanError error;
    const Span<const uint8_t> bytes(decode_blob_.data(), decode_blob_.size());
    Status status = reader_.Open(bytes, *buffer_, &error);
    if (status.ok()) status = reader_.NextMove(*buffer_, &error);
    if (!status.ok()) {
      Fail(move.pointer, std::string("the core refuses this move's records (") + PlanFieldName(error.field) + ": " +
                             status.name() + ")");
    }
    return *buffer_;
  }

  // Limits, "fit", table refinement and segment runs for one move.
  void Segment(PlannedMove& move, bool rest_after) {
    const uint32_t axes = static_cast<uint32_t>(program_.axis_count());
    if (move.fit) {
      const uint32_t fitted = EstimateFitTicks(program_, move, move.ticks, velocity_before_, rest_after);
      if (fitted > move.ticks) SetTicks(move, fitted);
    }
    move.table_tolerance_counts = kTableShare * program_.tolerance_counts;
    BuildTable(move);
    for (int fit_round = 0, refinement = 0;;) {
      const MoveStorage& core = Decode(move);
      MovePassInput input;
      input.program = &program_;
      input.move = &move;
      input.core = &core;
      input.rest_after = rest_after;
      for (uint32_t a = 0; a < axes; ++a) {
        input.start[a] = move.index == 0 ? core.start(a) : stream_end_[a];
        input.velocity_before[a] = velocity_before_[a];
      }
      MovePassResult result = RunMovePass(input);
      if (result.violation) {
        if (!move.fit || result.violation->quantity == "position" || ++fit_round > kFitRetries) {
          Violation(move, *result.violation);
        }
        const uint32_t longer = std::max<uint32_t>(move.ticks + 1, static_cast<uint32_t>(std::ceil(move.ticks * 1.01)));
        SetTicks(move, longer);
        continue;
      }
      if (result.miss) {
        if (++refinement > kTableRefinements) Uncertifiable(move, *result.miss);
        move.table_tolerance_counts /= 4;
        BuildTable(move);
        continue;
      }
      move.runs = std::move(result.runs);
      move.segments = result.segments;
      move.max_velocity = std::move(result.max_velocity);
      move.max_acceleration = std::move(result.max_acceleration);
      for (uint32_t a = 0; a < axes; ++a) {
        stream_end_[a] = result.end[a];
        velocity_end_[a] = result.velocity_end[a];
      }
      break;
    }
    move.stretched = move.ticks > MoveTicks(move.requested_duration_s, program_.tick_hz,
                                            (move.profile_type == ProfileType::kTrapezoid ||
                                             move.profile_type == ProfileType::kScurve)
                                                ? DurationKind::kComputed
                                                : DurationKind::kGiven,
                                            program_.file, move.pointer);
    if (move.stretched) {
      program_.notes.push_back("move " + std::to_string(move.index) + ": \"fit\" stretched its duration from " +
                               Number(move.requested_duration_s) + " s to " + Number(move.duration_s()) +
                               " s so that every axis stays within its limits");
    }
  }

  [[noreturn]] void Violation(const PlannedMove& move, const LimitViolation& v) const {
    const AxisSpec& axis = program_.axes[v.axis];
    const double t = static_cast<double>(move.start_tick + v.tick) / program_.tick_hz;
    const double into = static_cast<double>(v.tick) / program_.tick_hz;
    std::string unit = axis.unit, limit_name;
    if (v.quantity == "velocity") {
      unit += "/s";
      limit_name = "v_max";
    } else if (v.quantity == "acceleration") {
      unit += "/s^2";
      limit_name = "a_max";
    } else {
      limit_name = v.value < v.limit ? "min" : "max";
    }
    std::string message = "move " + std::to_string(move.index) + ", axis \"" + axis.name + "\": " + v.quantity + " " +
                          Number(v.value) + " " + unit + " at t = " + Number(t) + " s (" + Number(into) +
                          " s into the move)";
    if (!v.where.empty()) message += " " + v.where;
    message += (v.quantity == "position" ? " is beyond " : " exceeds ") + limit_name + " " + Number(v.limit) + " " + unit;
    const std::vector<Keyframe>& keyframes = scenario_.moves[move.index].keyframes;
    if (!keyframes.empty()) throw KeyframeLimitError(program_.file, move.pointer, keyframes, v.tick, message);
    if (v.quantity == "position") {
      Fail(move.pointer + "/path", message);
    }
    message += move.fit ? " even after stretching" : "; lengthen the move or set \"fit\": true in its profile";
    Fail(move.pointer + "/profile", message);
  }

  [[noreturn]] void Uncertifiable(const PlannedMove& move, const CoreMiss& miss) const {
    Fail(move.pointer, "cannot certify: at the move's tick " + std::to_string(miss.tick) + " the core's fixed point puts axis \"" +
                           program_.axes[miss.axis].name + "\" " + Number(miss.error_counts) +
                           " counts from the reference, beyond tolerance_counts " +
                           Number(program_.tolerance_counts) + " (a path too fast or too long for the core's resolution)");
  }

  const Scenario& scenario_;
  TickObserver* observer_;
  Program program_;
  std::unique_ptr<HostMoveBuffer> buffer_;
  PlanReader reader_;
  std::vector<uint8_t> decode_blob_;
  std::vector<int64_t> previous_end_;  // Q40.24 end of the previous move's curve
  PositionQ32_32 stream_end_[kMaxPlanAxes];
  double velocity_end_[kMaxPlanAxes] = {};
  double velocity_before_[kMaxPlanAxes] = {};
  uint64_t next_start_ = 0;
};

}  // namespace

Program PlanScenario(const Scenario& scenario, const PlanOptions& options) {
  Planner planner(scenario, options);
  return planner.Run();
}

}  // namespace glidepath::host
