// interpolator: producer and consumer on two threads, through a stop and its acknowledgement.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

#include "glidepath/interpolator/interpolator.h"
#include "interpolator_test_util.h"
#include "under_emulation.h"

namespace glidepath {
namespace {

using Interp = Interpolator<2, 16>;
using Seg = Interp::SegmentType;

constexpr uint32_t kPlanBTags = 1000000;
// Plan A's segments, plan B's, and the moving ticks before the stop (plan A lasts ~4.5 ticks a
// segment, so the stop comes first).
constexpr size_t kPlanASegments = 60000;
constexpr size_t kPlanBSegments = 20000;
constexpr uint64_t kTicksBeforeStop = 200000;

// A chain of short segments from `start`, tags first_tag, first_tag + 1, ...
void AppendChain(std::vector<Seg>& plan, const PositionQ32_32 (&start)[2], size_t count,
                 uint32_t first_tag, std::mt19937_64& rng) {
  PositionQ32_32 end[2] = {start[0], start[1]};
  for (size_t i = 0; i < count; ++i) {
    Seg s;
    s.ticks = 1 + static_cast<uint32_t>(rng() % 8);
    s.axis_count = 2;
    s.tag = first_tag + static_cast<uint32_t>(i);
    for (int a = 0; a < 2; ++a) {
      const int64_t v = testing::RandomRaw(rng, int64_t{20} << 32);
      const int64_t target = end[a].raw() + testing::RandomRaw(rng, int64_t{s.ticks} * (int64_t{20} << 32));
      s.axes[a] = *AxisCubic::FromHermite(end[a], VelocityQ32_32::FromRaw(v), PositionQ32_32::FromRaw(target),
                                          VelocityQ32_32::FromRaw(v), s.ticks);
      end[a] = s.axes[a].end_position();
    }
    plan.push_back(s);
  }
}

TEST(InterpolatorThreads, ProducerAndConsumerAgreeThroughAStop) {
  if (testing::kUnderEmulation) GTEST_SKIP() << "two spinning threads stall under qemu-user; run natively";
  std::mt19937_64 rng(71001);
  static Interp interp;
  testing::ResetAt(interp, {0, 0});
  std::vector<Seg> plan_a;
  const PositionQ32_32 origin[2] = {PositionQ32_32::FromRaw(0), PositionQ32_32::FromRaw(0)};
  AppendChain(plan_a, origin, kPlanASegments, 0, rng);
  std::vector<Seg> plan_b;
  plan_b.reserve(kPlanBSegments);  // the producer fills it while the consumer reads: no reallocation
  std::atomic<bool> producer_ok{true};

  std::thread producer([&] {
    std::mt19937_64 producer_rng(71002);
    size_t next = 0;
    bool acknowledged = false;
    for (;;) {
      if (!acknowledged && interp.stop_requested()) {
        PositionQ32_32 rest[2];
        if (!interp.AcknowledgeStop(Span<PositionQ32_32>(rest, 2)).ok()) producer_ok = false;
        AppendChain(plan_b, rest, kPlanBSegments, kPlanBTags, producer_rng);
        plan_b.back().last = true;
        acknowledged = true;
        next = 0;
      }
      const std::vector<Seg>& plan = acknowledged ? plan_b : plan_a;
      if (next == plan.size()) {
        if (acknowledged) return;
        std::this_thread::yield();  // plan A is used up: wait for the stop
        continue;
      }
      const Status pushed = interp.TryPush(plan[next]);
      if (pushed.ok()) {
        ++next;
      } else if (pushed == Status::Full() || pushed == Status::Unavailable()) {
        std::this_thread::yield();
      } else {
        producer_ok = false;
        return;
      }
    }
  });

  AxisSetpoint out[2], previous[2] = {};
  const Seg* running = nullptr;
  uint32_t k = 0;
  uint64_t moving_ticks = 0;
  bool stopped_once = false, in_plan_b = false;
  uint32_t expected_tag = 0;
  std::vector<AccelQ32_32> limits(2, AccelQ32_32::FromRaw(int64_t{1} << 30));
  for (;;) {
    if (!stopped_once && moving_ticks == kTicksBeforeStop) {
      ASSERT_TRUE(interp.RequestStop(Span<const AccelQ32_32>(limits.data(), limits.size())).ok());
      stopped_once = true;
    }
    const RunState state = interp.Tick(out);
    // The tick that returns kFinished still advances: it gives the last segment's last setpoint.
    if (state == RunState::kMoving || state == RunState::kFinished) {
      ++moving_ticks;
      const uint32_t tag = interp.tag();
      if (running == nullptr || tag != running->tag || k == running->ticks) {
        if (!in_plan_b && tag >= kPlanBTags) {
          in_plan_b = true;
          expected_tag = kPlanBTags;
        }
        ASSERT_EQ(tag, expected_tag) << "a segment was lost, doubled or reordered";
        ++expected_tag;
        running = in_plan_b ? &plan_b[tag - kPlanBTags] : &plan_a[tag];
        k = 0;
      }
      ++k;
      for (int a = 0; a < 2; ++a) ASSERT_EQ(out[a].position, *running->axes[a].SetpointAt(k));
      if (state == RunState::kFinished) break;
    } else if (state == RunState::kStopping) {
      running = nullptr;  // the stop's own profile: checked elsewhere
    } else {
      // Holding (underrun or stopped): the last setpoint again, at zero velocity.
      for (int a = 0; a < 2; ++a) {
        ASSERT_EQ(out[a].position, previous[a].position);
        ASSERT_EQ(out[a].velocity.raw(), 0);
      }
      if (state == RunState::kUnderrun && running != nullptr) {
        ASSERT_EQ(k, running->ticks);
      }
      std::this_thread::yield();
    }
    previous[0] = out[0];
    previous[1] = out[1];
  }
  producer.join();
  EXPECT_TRUE(producer_ok.load());
  EXPECT_TRUE(in_plan_b);
  EXPECT_EQ(expected_tag, kPlanBTags + kPlanBSegments);  // all of plan B ran, in order
  EXPECT_EQ(interp.state(), RunState::kFinished);
}

}  // namespace
}  // namespace glidepath
