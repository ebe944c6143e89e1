// The simulation over the plan's runtime (StreamTickSource: planner stage, segment queue,
// interpolator): faults answered by the core itself, through the fake devices.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/profiles/encode_profile.h"
#include "glidepath/host/profiles/profile.h"
#include "glidepath/host/planner/stream_tick_source.h"
#include "glidepath/host/sim/simulation.h"
#include "plan_blob_helpers.h"

namespace glidepath::host {
namespace {

class MemoryTrace final : public TraceSink {
 public:
  void Row(const TraceRow& row) override { rows.push_back(row); }
  std::vector<TraceRow> rows;
};

// Two axes in counts (counts_per_unit 1), eased straight moves: out with a dwell and a trigger,
// and back.
struct PlanCase {
  SimProgram program;
  std::vector<uint8_t> blob;
};

EncodedMove EasedMove(const std::vector<double>& from, const std::vector<double>& to, uint32_t ticks,
                      uint32_t dwell, uint32_t trigger) {
  EncodedMove move = testing::StraightMove(from, to, ticks, 16, dwell, trigger);
  const ProfileDesc profile = EncodeProfile(Profile::Ease(0.3, 0.7, ticks / 1000.0));
  move.profile_type = static_cast<ProfileType>(profile.type);
  move.profile_pieces.assign(profile.pieces, profile.pieces + profile.piece_count);
  return move;
}

PlanCase Case() {
  PlanCase c;
  PlanContents plan;
  plan.tick_hz = 1000;
  PlanAxis axis;
  axis.a_max = AccelQ32_32::FromRaw(static_cast<int64_t>(0.12 * 4294967296.0));  // 120000 counts/s^2
  plan.axes = {axis, axis};
  plan.moves.push_back(EasedMove({0, 0}, {40000, -16000}, 2000, 500, 50));
  plan.moves.push_back(EasedMove({40000, -16000}, {0, 0}, 1500, 0, 0));
  c.blob = EncodePlan(plan);
  c.program.tick_hz = 1000;
  c.program.axes = {SimAxis{"x", "counts", 1.0, 60000.0, 120000.0}, SimAxis{"y", "counts", 1.0, 60000.0, 120000.0}};
  return c;
}

struct Ran {
  SimReport report;
  MemoryTrace trace;
  std::vector<double> exact;  // x's unrounded positions, per tick
};

Ran RunCase(const std::vector<Fault>& faults) {
  PlanCase c = Case();
  Stream stream(c.blob, "plan.bin");
  c.program.program_ticks = stream.last_tick() + 1;
  StreamTickSource source(stream);
  FakeClock clock(1000);
  PlantConfig plants;
  plants.axes.resize(2);
  SimRig rig(c.program, plants);
  Ran ran;
  SimRunOptions options;
  options.sinks.push_back(&ran.trace);
  ran.report = RunSimulation(c.program, faults, source, clock, rig, options);
  return ran;
}

Fault At(FaultType type, uint64_t tick, int axis = -1, uint64_t duration = 0) {
  Fault f;
  f.type = type;
  f.at_tick = tick;
  f.at_s = tick / 1000.0;
  f.axis = axis;
  f.duration_ticks = duration;
  f.duration_s = duration / 1000.0;
  f.message = "overcurrent";
  return f;
}

TEST(PlanSource, RunsThePlanWithItsDwellAndTrigger) {
  const Ran ran = RunCase({});
  ASSERT_EQ(ran.report.outcome, SimOutcome::kCompleted) << ran.report.message;
  EXPECT_EQ(ran.report.ticks, 2000u + 500u + 1500u + 1u);
  EXPECT_EQ(ran.trace.rows.front().axes[0].setpoint, 0);
  EXPECT_EQ(ran.trace.rows[2000].axes[0].setpoint, 40000);
  EXPECT_EQ(ran.trace.rows.back().axes[1].setpoint, 0);
  EXPECT_EQ(ran.report.trigger_pulses, 1u);
  ASSERT_EQ(ran.report.dwells.size(), 1u);
  EXPECT_EQ(ran.report.dwells[0].first, 2001u);
  EXPECT_EQ(ran.report.dwells[0].last, 2500u);
  EXPECT_TRUE(ran.trace.rows[2001].trigger);
  EXPECT_TRUE(ran.trace.rows[2050].trigger);
  EXPECT_FALSE(ran.trace.rows[2051].trigger);
  // The largest acceleration of the setpoints, measured over 10-tick windows, bounds the error.
  for (size_t axis = 0; axis < 2; ++axis) {
    double peak = 0.0;
    for (size_t t = 10; t + 10 < ran.trace.rows.size(); ++t) {
      const double second = ran.trace.rows[t + 10].axes[axis].setpoint - 2.0 * ran.trace.rows[t].axes[axis].setpoint +
                            ran.trace.rows[t - 10].axes[axis].setpoint;
      peak = std::max(peak, std::fabs(second) / 1e-4);  // (10 ticks)^2 = 1e-4 s^2
    }
    const double bound = PredictedMaxFollowingError(ServoSettings{}, 1000, peak * 1.05 + 1000.0);
    EXPECT_LE(ran.report.axes[axis].max_following_error, bound);
    EXPECT_GE(ran.report.axes[axis].max_following_error, 0.5 * SteadyFollowingError(ServoSettings{}, peak));
  }
}

TEST(PlanSource, EstopIsTheCoresControlledStop) {
  const Ran ran = RunCase({At(FaultType::kEstop, 1000)});
  ASSERT_EQ(ran.report.outcome, SimOutcome::kStopped) << ran.report.message;
  const StopReport& stop = *ran.report.stop;
  // x moves fastest in counts/s and has the same a_max as y: it is the limiting axis.
  const AxisStop& x = stop.axes[0];
  EXPECT_GT(x.velocity_at_request, 10000.0);
  EXPECT_NEAR(x.distance, x.bound_distance, 0.01 * x.bound_distance + 2.0);
  const AxisStop& y = stop.axes[1];
  EXPECT_GE(y.distance, y.bound_distance - 2.0);
  EXPECT_NEAR(y.distance / x.distance, 0.4, 0.01);  // the same ratio as the move: along the path
  const double a_max = 120000.0 / 1e6;               // counts per tick^2
  for (uint64_t t = stop.request_tick + 1; t < ran.trace.rows.size(); ++t) {
    for (size_t i = 0; i < 2; ++i) {
      const double second = ran.trace.rows[t].axes[i].setpoint - 2.0 * ran.trace.rows[t - 1].axes[i].setpoint +
                            ran.trace.rows[t - 2].axes[i].setpoint;
      ASSERT_LE(std::fabs(second), a_max + 2.0) << "tick " << t;
    }
  }
  EXPECT_LE(x.max_step_counts, x.step_bound_counts + 1.0);
  EXPECT_NEAR((stop.rest_tick - stop.request_tick) / 1000.0, x.velocity_at_request / 120000.0, 0.003);
}

TEST(PlanSource, StarvedQueueIsTheCoresUnderrun) {
  const Ran ran = RunCase({At(FaultType::kStarve, 500, -1, 1500)});
  ASSERT_EQ(ran.report.outcome, SimOutcome::kCompleted) << ran.report.message;
  EXPECT_GT(ran.report.underrun_ticks, 0u);
  EXPECT_LT(ran.report.underrun_ticks, 1500u);  // the queue covers part of the starve
  EXPECT_EQ(ran.report.ticks, 4001u + ran.report.underrun_ticks);
  EXPECT_EQ(ran.trace.rows.back().axes[0].setpoint, 0);
  for (const TraceRow& row : ran.trace.rows) {
    if (row.state == SourceState::kUnderrun) {
      ASSERT_EQ(row.axes[0].feed_forward, 0.0);
    }
  }
}

TEST(PlanSource, DeadDriveStopsTheOthersThroughTheCore) {
  const Ran ran = RunCase({At(FaultType::kDriveTimeout, 800, 1)});
  ASSERT_EQ(ran.report.outcome, SimOutcome::kDriveFailed);
  EXPECT_NE(ran.report.message.find("axis \"y\": drive stopped answering (timeout) at 0.800 s"), std::string::npos)
      << ran.report.message;
  EXPECT_EQ(ran.trace.rows.back().state, SourceState::kStopped);
}

}  // namespace
}  // namespace glidepath::host
