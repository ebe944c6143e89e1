// MovePass: the reference tick by tick, the limit checks, and greedy segmentation against it.
#include "glidepath/host/planner/move_pass.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "glidepath/host/geometry/corners.h"
#include "glidepath/planner/move_sampler.h"
#include "glidepath/segment/axis_cubic.h"
#include "glidepath/common/message_text.h"

namespace glidepath::host {

namespace {

constexpr uint32_t kRing = 1024;               // > kMaxPlannerSegmentTicks + 1
constexpr double kSlack = 1e-9;                // relative slack on limits (the profiles' own)

double Norm(const Point& p, int axes) {
  double sum = 0;
  for (int i = 0; i < axes; ++i) sum += p[i] * p[i];
  return std::sqrt(sum);
}

// The ticks of one move: the reference computed ahead into a ring, limits checked as it goes.
class ReferenceWindow {
 public:
  ReferenceWindow(const MovePassInput& in, MovePassResult& out)
      : in_(in), out_(out), cursor_(*in.move->reference), axes_(static_cast<int>(in.program->axis_count())),
        positions_(static_cast<std::size_t>(kRing) * axes_), pieces_(kRing) {
    const PlannedMove& move = *in.move;
    for (std::size_t i = 0; i + 1 < move.path->piece_count(); ++i) corner_.push_back(IsCorner(*move.path, i));
    out.max_velocity.assign(axes_, 0.0);
    out.max_acceleration.assign(axes_, 0.0);
    out.max_jerk.assign(axes_, 0.0);
  }

  // Computes the reference up to tick j (inclusive). Returns false when a limit broke.
  bool Ensure(uint32_t j) {
    while (next_ <= j) {
      if (!ComputeTick(next_)) return false;
      ++next_;
    }
    return true;
  }

  // Counts at tick j (already computed, within the ring).
  double Position(uint32_t j, int axis) const { return positions_[static_cast<std::size_t>(j % kRing) * axes_ + axis]; }
  // The smallest forced boundary after j, or UINT32_MAX: the two ticks around every piece change.
  uint32_t NextForced(uint32_t j) {
    while (!forced_.empty() && forced_.front() <= j) forced_.pop_front();
    return forced_.empty() ? UINT32_MAX : forced_.front();
  }
  const double* velocity_end() const { return velocity_; }

 private:
  bool ComputeTick(uint32_t j) {
    const PlannedMove& move = *in_.move;
    const Program& program = *in_.program;
    const double tau = static_cast<double>(j) / move.ticks;
    const ReferenceState state = cursor_.Advance(tau);
    const double hz = program.tick_hz;
    const std::size_t piece = state.at.piece;
    std::string step_where;
    bool step = false;
    if (j == 0) {
      step = true;
      step_where = "at the start of the move";
    } else if (piece != pieces_[(j - 1) % kRing]) {
      for (std::size_t p = pieces_[(j - 1) % kRing]; p < piece; ++p) step = step || corner_[p];
      if (step) step_where = "at the corner between pieces " + std::to_string(piece - 1) + " and " + std::to_string(piece);
      if (forced_.empty() || forced_.back() < j - 1) forced_.push_back(j - 1);
      forced_.push_back(j);
    }
    for (int a = 0; a < axes_; ++a) {
      const AxisSpec& axis = program.axes[a];
      const double p = state.position[a], v = state.velocity[a], acc = state.acceleration[a];
      positions_[static_cast<std::size_t>(j % kRing) * axes_ + a] = p * program.counts_per_unit[a];
      double accel = std::fabs(acc);
      std::string where;
      if (step) {
        const double before = j == 0 ? in_.velocity_before[a] : velocity_[a];
        const double jump = std::fabs(v - before) * hz;
        if (jump > accel) {
          accel = jump;
          where = step_where;
        }
      }
      if (j == move.ticks && in_.rest_after && std::fabs(v) * hz > accel) {
        accel = std::fabs(v) * hz;
        where = "at the end of the move, where the axis must stop";
      }
      out_.max_velocity[a] = std::max(out_.max_velocity[a], std::fabs(v));
      out_.max_acceleration[a] = std::max(out_.max_acceleration[a], accel);
      if (j > 0) out_.max_jerk[a] = std::max(out_.max_jerk[a], std::fabs(acc - acceleration_[a]) * hz);
      velocity_[a] = v;
      acceleration_[a] = acc;
      if (!in_.check_limits) continue;
      const double scale = std::max(1.0, std::fabs(p));
      if (axis.min && p < *axis.min - kSlack * scale) return Violate("position", a, j, p, *axis.min, "");
      if (axis.max && p > *axis.max + kSlack * scale) return Violate("position", a, j, p, *axis.max, "");
      if (axis.v_max && std::fabs(v) > *axis.v_max * (1 + kSlack)) return Violate("velocity", a, j, v, *axis.v_max, "");
      if (axis.a_max && accel > *axis.a_max * (1 + kSlack)) {
        return Violate("acceleration", a, j, where.empty() ? acc : accel, *axis.a_max, where);
      }
    }
    pieces_[j % kRing] = piece;
    if (j == move.ticks) {
      for (int a = 0; a < axes_; ++a) out_.velocity_end[a] = velocity_[a];
    }
    return true;
  }

  bool Violate(const char* quantity, int axis, uint32_t j, double value, double limit, const std::string& where) {
    out_.violation = LimitViolation{quantity, static_cast<uint32_t>(axis), j, value, limit, where};
    return false;
  }

  const MovePassInput& in_;
  MovePassResult& out_;
  ReferenceCursor cursor_;
  int axes_;
  std::vector<double> positions_;
  std::vector<std::size_t> pieces_;
  std::vector<bool> corner_;
  std::deque<uint32_t> forced_;
  double velocity_[kMaxPlanAxes] = {};
  double acceleration_[kMaxPlanAxes] = {};
  uint32_t next_ = 0;
};

void AppendRun(std::vector<PlanRun>& runs, uint32_t ticks) {
  if (!runs.empty() && runs.back().segment_ticks == ticks) {
    ++runs.back().count;
  } else {
    runs.push_back(PlanRun{ticks, 1});
  }
}

}  // namespace

MovePassResult RunMovePass(const MovePassInput& in) {
  MovePassResult out;
  ReferenceWindow window(in, out);
  const PlannedMove& move = *in.move;
  const uint32_t axes = static_cast<uint32_t>(in.program->axis_count());
  const uint32_t k_ticks = move.ticks;
  const double tolerance = in.program->tolerance_counts;

  // The runtime samples boundaries in order, each lookup hinted by the one before: `committed`
  // is that sampler, copied for every attempt so that a failed attempt leaves no trace.
  MoveSampler committed;
  committed.Start(*in.core, axes);
  MovePoint boundary;
  PositionQ32_32 end[kMaxPlanAxes];
  for (uint32_t a = 0; a < axes; ++a) end[a] = in.start[a];
  if (!window.Ensure(0)) return out;
  if (const Status first = committed.Sample(0, &boundary); !first.ok()) {
    out.miss = CoreMiss{0, 0, INFINITY, first.name()};
    return out;
  }

  uint32_t preferred = 16;
  int successes = 0;
  uint32_t j = 0;
  AxisCubic cubics[kMaxPlanAxes];
  while (j < k_ticks) {
    const uint32_t horizon = std::min(k_ticks, j + kMaxPlannerSegmentTicks);
    if (!window.Ensure(horizon)) return out;
    uint32_t limit = horizon - j;
    const uint32_t forced = window.NextForced(j);
    if (forced != UINT32_MAX && forced - j < limit) limit = forced - j;
    uint32_t n = std::min(preferred, limit);
    for (;;) {
      MoveSampler attempt = committed;
      MovePoint next;
      const Status sampled = attempt.Sample(j + n, &next);
      bool ok = sampled.ok();
      double worst = 0;
      uint32_t worst_axis = 0, worst_tick = j + 1;
      for (uint32_t a = 0; ok && a < axes; ++a) {
        const Result<AxisCubic> cubic =
            AxisCubic::FromHermite(end[a], boundary.velocity[a], next.position[a], next.velocity[a], n);
        if (!cubic.ok()) {
          ok = false;
          break;
        }
        cubics[a] = *cubic;
        ForwardDifferenceState state = cubic->StartState();
        for (uint32_t step = 1; step <= n; ++step) {
          state.Step();
          const double error = std::fabs(static_cast<double>(state.position) / kQ32Scale - window.Position(j + step, static_cast<int>(a)));
          if (error > worst) {
            worst = error;
            worst_axis = a;
            worst_tick = j + step;
          }
        }
      }
      ok = ok && worst <= tolerance;
      if (ok) {
        committed = attempt;
        boundary = next;
        for (uint32_t a = 0; a < axes; ++a) end[a] = cubics[a].end_position();
        AppendRun(out.runs, n);
        ++out.segments;
        out.max_unrounded_error_counts = std::max(out.max_unrounded_error_counts, worst);
        j += n;
        if (n == preferred && ++successes >= 4 && preferred < kMaxPlannerSegmentTicks) {
          preferred *= 2;
          successes = 0;
        }
        break;
      }
      if (n == 1) {
        out.miss = CoreMiss{worst_tick, worst_axis, worst, sampled.ok() ? nullptr : sampled.name()};
        return out;
      }
      n = std::max<uint32_t>(1, n / 2);
      preferred = n;
      successes = 0;
    }
  }
  for (uint32_t a = 0; a < axes; ++a) out.end[a] = end[a];
  return out;
}

uint32_t EstimateFitTicks(const Program& program, const PlannedMove& move, uint32_t ticks,
                          const double* velocity_before, bool rest_after) {
  const int axes = static_cast<int>(program.axis_count());
  const double hz = program.tick_hz;
  // The reference over a unit duration: velocities then scale as 1/T, accelerations as 1/T^2.
  const ReferenceMove unit(*move.path, *move.table, *move.profile, 1.0);
  double duration = static_cast<double>(ticks) / hz;
  auto need = [&](double t) { duration = std::max(duration, t); };
  constexpr int kSamples = 4096;
  ReferenceCursor cursor(unit);
  for (int i = 0; i <= kSamples; ++i) {
    const ReferenceState s = cursor.Advance(static_cast<double>(i) / kSamples);
    for (int a = 0; a < axes; ++a) {
      const AxisSpec& axis = program.axes[a];
      if (axis.v_max) need(std::fabs(s.velocity[a]) / *axis.v_max);
      if (axis.a_max) need(std::sqrt(std::fabs(s.acceleration[a]) / *axis.a_max));
      // Steps at rest ends, over one tick: |v| / T * hz <= a_max.
      const bool rest_end = (i == 0 && velocity_before[a] == 0) || (i == kSamples && rest_after);
      if (axis.a_max && rest_end) need(std::fabs(s.velocity[a]) * hz / *axis.a_max);
    }
  }
  // Steps at corners: the change of direction times the speed there.
  const ArcLengthTable& table = *move.table;
  for (std::size_t p = 0; p + 1 < move.path->piece_count(); ++p) {
    if (!IsCorner(*move.path, p)) continue;
    const double s_join = table.PieceStart(p + 1) / table.length();
    double lo = 0, hi = 1;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (move.profile->Evaluate(mid).s < s_join ? lo : hi) = mid;
    }
    const double speed = table.length() * move.profile->Evaluate(hi).ds_dtau;
    const Point before = PieceDerivative(move.path->piece(p), axes, 1.0);
    const Point after = PieceDerivative(move.path->piece(p + 1), axes, 0.0);
    const double nb = Norm(before, axes), na = Norm(after, axes);
    for (int a = 0; a < axes; ++a) {
      const AxisSpec& axis = program.axes[a];
      if (!axis.a_max || nb == 0 || na == 0) continue;
      need(std::fabs(after[a] / na - before[a] / nb) * speed * hz / *axis.a_max);
    }
  }
  const double exact = std::ceil(duration * hz);
  return static_cast<uint32_t>(std::min<double>(std::max<double>(exact, ticks), 0x7FFFFFFF));
}

}  // namespace glidepath::host
