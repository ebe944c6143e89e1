// Seeded property tests of the core's plan loader over every single-bit flip (all eight bits of
// every byte) and every truncation of valid plans (hand-built and planned from the examples), and over the same flips with the CRC
// recomputed, which reach the structural checks: each is refused with a status naming its field,
// or (resealed only) describes another valid plan that then streams to its end without a trap.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/plan/plan_error.h"
#include "glidepath/planner/plan_runner.h"
#include "plan_blob_helpers.h"

namespace glidepath::host {
namespace {

using Runner = PlanRunner<8, 8>;

// Hand-built valid plans that differ in what they exercise: dwell and trigger, axis limits, many runs,
// eight axes, one tick at the edge of the position range.
std::vector<PlanContents> Plans() {
  std::vector<PlanContents> plans;
  plans.push_back(testing::TwoMovePlan());

  PlanContents limited;
  limited.tick_hz = 20000;
  PlanAxis axis;
  axis.min_counts = -5000;
  axis.max_counts = 5000;
  axis.v_max = VelocityQ32_32::FromRaw(int64_t{3} << 32);
  axis.a_max = AccelQ32_32::FromRaw(int64_t{1} << 30);
  limited.axes = {axis, PlanAxis{}, PlanAxis{}};
  limited.moves.push_back(testing::StraightMove({0, 0, 0}, {-4000, 123.25, 7}, 3000, 64));
  limited.moves.push_back(testing::StraightMove({-4000, 123.25, 7}, {0, 0, 0}, 5, 2, 4, 4));
  limited.moves.push_back(testing::StraightMove({0, 0, 0}, {1, -1, 0.5}, 7, 7, 1, 0));
  plans.push_back(limited);

  PlanContents wide;
  wide.tick_hz = 100;
  wide.axes.assign(8, PlanAxis{});
  wide.moves.push_back(testing::StraightMove({0, 1, 2, 3, 4, 5, 6, 7}, {-7, 6, -5, 4, -3, 2, -1, 0}, 33, 5));
  plans.push_back(wide);

  PlanContents edge;
  edge.tick_hz = 1;
  edge.axes = {PlanAxis{}};
  edge.moves.push_back(testing::StraightMove({-1000000000.0}, {1000000000.0}, 1024, 1024));
  plans.push_back(edge);
  return plans;
}

// The blobs: the hand-built plans above, then what the planner writes for two shipped examples
// (curved multi-piece tables and S-curve profiles, which the hand-built ones lack).
std::vector<std::vector<uint8_t>> Blobs() {
  std::vector<std::vector<uint8_t>> blobs;
  for (const PlanContents& plan : Plans()) blobs.push_back(EncodePlan(plan));
  for (const char* example : {"arc_constant_speed.json", "scurve_single_axis.json"}) {
    const std::string file = std::string(GLIDEPATH_SOURCE_DIR) + "/host_sim/examples/" + example;
    blobs.push_back(PlanScenario(ReadScenarioFile(file)).blob);
  }
  return blobs;
}

Runner& SharedRunner() {
  static auto* runner = new Runner();  // large: off the stack, reused
  return *runner;
}

// Loads the blob; on success streams every tick (bounded) with the queue kept full.
// Returns the load status; *streamed says whether it ran to the program's end.
Status LoadAndStream(const std::vector<uint8_t>& blob, PlanError* error, bool* streamed, uint64_t max_ticks = 20000) {
  Runner& runner = SharedRunner();
  *streamed = false;
  const Status loaded = runner.Load(Span<const uint8_t>(blob.data(), blob.size()), error);
  if (!loaded.ok()) return loaded;
  AxisSetpoint out[8];
  const uint64_t last = runner.last_tick() < max_ticks ? runner.last_tick() : max_ticks;
  for (uint64_t t = 0; t <= last; ++t) {
    const Status filled = runner.Fill();
    if (!filled.ok() && filled != Status::Unavailable()) return loaded;  // planner refused: a status
    runner.Tick(Span<AxisSetpoint>(out, runner.axis_count()));
  }
  *streamed = true;
  return loaded;
}

TEST(PlanCorruptionProperty, EveryBitFlipAndEveryTruncationIsRefusedWithItsField) {
  int plans_checked = 0;
  for (const std::vector<uint8_t>& blob : Blobs()) {
    PlanError error;
    bool streamed = false;
    ASSERT_TRUE(LoadAndStream(blob, &error, &streamed).ok());
    ASSERT_TRUE(streamed);
    for (std::size_t i = 0; i < blob.size(); ++i) {
      for (int bit = 0; bit < 8; ++bit) {
        std::vector<uint8_t> bad = blob;
        bad[i] ^= static_cast<uint8_t>(1u << bit);
        error = PlanError{};
        const Status status = LoadAndStream(bad, &error, &streamed);
        ASSERT_EQ(status, Status::CorruptData()) << "plan " << plans_checked << " byte " << i << " bit " << bit;
        ASSERT_NE(error.field, PlanField::kNone) << "byte " << i << " bit " << bit;
      }
    }
    for (std::size_t n = 0; n < blob.size(); ++n) {
      const std::vector<uint8_t> cut(blob.begin(), blob.begin() + static_cast<std::ptrdiff_t>(n));
      error = PlanError{};
      ASSERT_EQ(LoadAndStream(cut, &error, &streamed), Status::CorruptData()) << "cut at " << n;
      ASSERT_NE(error.field, PlanField::kNone) << "cut at " << n;
    }
    // One byte more is not a plan either.
    std::vector<uint8_t> longer = blob;
    longer.push_back(0);
    ASSERT_EQ(LoadAndStream(longer, &error, &streamed), Status::CorruptData());
    ++plans_checked;
  }
  EXPECT_EQ(plans_checked, 6);
}

// The bytes whose every flip the structure checks must catch even with the CRC recomputed: the
// header's magic, version, sizes, counts, totals and reserved fields (all but the tick rate,
// which may be any value), and in each move record the framing (sizes, ticks, dwell, counts,
// reserved) and the runs. Numeric payload (axis limits, curve coefficients, table values, the
// trigger pulse, the profile type) has no redundancy besides the CRC, so a flip there may give
// another valid plan.
std::vector<bool> StructuralBytes(const std::vector<uint8_t>& blob) {
  std::vector<bool> structural(blob.size(), false);
  for (std::size_t i = 0; i < kPlanHeaderBytes; ++i) structural[i] = i < 12 || i >= 16;
  const uint32_t axes = blob[20];
  std::size_t move = kPlanHeaderBytes + axes * kPlanAxisBytes;
  while (move + kPlanChecksumBytes < blob.size()) {
    const uint32_t record = testing::GetU32(blob, move);
    // Not the trigger pulse (12..15: any value up to the dwell) nor the profile type (32).
    for (std::size_t i = 0; i < kPlanMoveHeaderBytes; ++i) structural[move + i] = (i < 12 || i >= 16) && i != 32;
    const uint32_t runs = testing::GetU32(blob, move + 28);
    for (std::size_t i = 0; i < runs * kPlanRunBytes; ++i) structural[move + record - runs * kPlanRunBytes + i] = true;
    move += record;
  }
  return structural;
}

// With the CRC recomputed, a flip is caught by the structure checks, or gives another plan that
// the core accepts and that must then stream to its end (or stop with a planner status) without
// a trap; the asan stage also checks that nothing is read out of bounds.
TEST(PlanCorruptionProperty, ResealedBitFlipsAreRefusedOrStreamSafely) {
  std::mt19937_64 rng(81001);
  int refused = 0, accepted = 0, structural_checked = 0;
  for (const std::vector<uint8_t>& blob : Blobs()) {
    const std::vector<bool> structural = StructuralBytes(blob);
    for (std::size_t i = 0; i + kPlanChecksumBytes < blob.size(); ++i) {
      for (int bit = 0; bit < 8; ++bit) {
        if (!structural[i] && rng() % 8 != 0) continue;  // a sample of the payload
        std::vector<uint8_t> bad = blob;
        bad[i] ^= static_cast<uint8_t>(1u << bit);
        testing::Reseal(bad);
        PlanError error;
        bool streamed = false;
        const Status status = LoadAndStream(bad, &error, &streamed, 3000);
        if (structural[i]) {
          ++structural_checked;
          ASSERT_FALSE(status.ok()) << "structural byte " << i << " bit " << bit << " accepted";
        }
        if (status.ok()) {
          ++accepted;
          continue;
        }
        ++refused;
        ASSERT_TRUE(status == Status::CorruptData() || status == Status::Full() || status == Status::Overflow() ||
                    status == Status::OutOfRange() || status == Status::InvalidArgument())
            << "byte " << i << " bit " << bit << ": " << status.name();
        if (status == Status::CorruptData() || status == Status::Full()) {
          ASSERT_NE(error.field, PlanField::kNone) << "byte " << i << " bit " << bit;
        }
      }
    }
  }
  RecordProperty("refused", refused);
  RecordProperty("accepted", accepted);
  EXPECT_GT(structural_checked, 3000);
  EXPECT_GT(accepted, 100);  // payload flips do reach the stream
}

}  // namespace
}  // namespace glidepath::host
