// plan.bin segments moves (plan_format.h): encoded, validated by PlanReader, streamed by the core.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "glidepath/common/message_text.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/plan/plan_reader.h"
#include "glidepath/segment/axis_cubic.h"
#include "plan_blob_helpers.h"

namespace glidepath::host {
namespace {

using testing::PutU32;
using testing::Reseal;

constexpr std::size_t kMove0 = kPlanHeaderBytes + 2 * kPlanAxisBytes;

PlanKnot Knot(double counts, double per_tick) {
  return {PositionQ32_32::FromRaw(std::llround(counts * kQ32Scale)),
          VelocityQ32_32::FromRaw(std::llround(per_tick * kQ32Scale))};
}

// Two axes: x(k) = 1000 (3 u^2 - 2 u^3), u = k / 200 (rest to rest), y = -x / 2, as 4 segments of
// 50 ticks (run 50 x 4), with a dwell of 20 and a trigger of 5; then a straight curve move back.
PlanContents SegmentsPlan() {
  PlanContents plan;
  plan.tick_hz = 1000;
  plan.axes = {PlanAxis{}, PlanAxis{}};
  EncodedMove move;
  move.ticks = 200;
  move.dwell_ticks = 20;
  move.trigger_ticks = 5;
  move.runs = {PlanRun{50, 4}};
  for (uint32_t knot = 0; knot <= 4; ++knot) {
    const double u = knot / 4.0;
    const double x = 1000 * (3 * u * u - 2 * u * u * u), v = 1000 * (6 * u - 6 * u * u) / 200;
    move.knots.push_back(Knot(x, v));
    move.knots.push_back(Knot(-x / 2, -v / 2));
  }
  plan.moves.push_back(move);
  plan.moves.push_back(testing::StraightMove({1000, -500}, {0, 0}, 100, 25));
  return plan;
}

Status OpenBlob(const std::vector<uint8_t>& blob, PlanError* error) {
  static auto* scratch = new MoveStorage();
  PlanReader reader;
  return reader.Open(Span<const uint8_t>(blob.data(), blob.size()), *scratch, error);
}

TEST(SegmentsMove, StreamsTheHermiteSegmentsItCarries) {
  const std::vector<uint8_t> blob = EncodePlan(SegmentsPlan());
  ASSERT_EQ(blob[kMove0 + 33], kPlanMoveKindSegments);
  Stream stream(blob, "plan.bin");
  ASSERT_EQ(stream.last_tick(), 200u + 20u + 100u);
  std::vector<AxisSetpoint> out;
  for (uint64_t t = 0; t <= stream.last_tick(); ++t) {
    const TickInfo info = stream.Tick(out);
    const double u = std::min(1.0, t / 200.0);
    double x = 1000 * (3 * u * u - 2 * u * u * u);
    if (t > 220) x = 1000 - 1000 * (t - 220) / 100.0;
    // The knots sample a cubic exactly, so the segments are that cubic to AxisCubic's rounding.
    ASSERT_NEAR(stream.ExactPosition(0), x, 1e-5) << t;
    ASSERT_NEAR(stream.ExactPosition(1), -x / 2, 1e-5) << t;
    EXPECT_EQ(info.trigger, t >= 201 && t <= 205) << t;
    EXPECT_EQ(info.move, t <= 220 ? 0u : 1u) << t;
  }
  EXPECT_EQ(out[0].position, 0);
}

TEST(SegmentsMove, ReaderGivesTheKnotsInPlace) {
  const std::vector<uint8_t> blob = EncodePlan(SegmentsPlan());
  MoveStorage move;
  PlanReader reader;
  ASSERT_TRUE(reader.Open(Span<const uint8_t>(blob.data(), blob.size()), move).ok());
  ASSERT_TRUE(reader.NextMove(move).ok());
  EXPECT_EQ(move.kind(), PlanMoveKind::kSegments);
  EXPECT_EQ(move.segment_count(), 4u);
  EXPECT_EQ(move.curve().piece_count(), 0u);
  EXPECT_EQ(move.end(0), Knot(1000, 0).position);
  PlanKnot knot;
  ASSERT_TRUE(reader.ReadKnot(move, 2, 1, &knot).ok());
  EXPECT_EQ(knot.position, Knot(-250, 0).position);
  EXPECT_EQ(reader.ReadKnot(move, 5, 0, &knot).code(), StatusCode::kOutOfRange);
  EXPECT_EQ(reader.ReadKnot(move, 0, 2, &knot).code(), StatusCode::kOutOfRange);
  ASSERT_TRUE(reader.NextMove(move).ok());
  EXPECT_EQ(reader.ReadKnot(move, 0, 0, &knot).code(), StatusCode::kInvalidArgument);
}

// Each corruption of the segments record: the field, and the byte the reader names.
TEST(SegmentsMove, CorruptRecordsNameTheirByte) {
  const std::vector<uint8_t> good = EncodePlan(SegmentsPlan());
  const std::size_t runs = kMove0 + kPlanMoveHeaderBytes, knots = runs + kPlanRunBytes;
  struct Case {
    const char* name;
    std::size_t at;
    uint32_t value;
    PlanField field;
    std::size_t byte;
  } cases[] = {
      {"segment count", kMove0 + 16, 5, PlanField::kMoveRecord, kMove0},  // the size no longer matches
      {"spans not zero", kMove0 + 20, 1, PlanField::kMoveRecord, kMove0 + 20},
      {"run count of segments", runs + 4, 3, PlanField::kRuns, runs},
      {"run ticks", runs, 49, PlanField::kRuns, runs},
      {"knot position beyond range", knots + 3 * kPlanKnotBytes + 4, 0x80000000u, PlanField::kSegments,
       knots + 3 * kPlanKnotBytes},
      {"knot velocity beyond range", knots + 4 * kPlanKnotBytes + 12, 0x40000000u, PlanField::kSegments,
       knots + 4 * kPlanKnotBytes},
  };
  for (const Case& c : cases) {
    std::vector<uint8_t> blob = good;
    PutU32(blob, c.at, c.value);
    Reseal(blob);
    PlanError error;
    EXPECT_EQ(OpenBlob(blob, &error).code(), StatusCode::kCorruptData) << c.name;
    EXPECT_EQ(error.field, c.field) << c.name;
    EXPECT_EQ(error.byte_offset, c.byte) << c.name;
  }
  // The curve move after it must start where the segments move's last knots are.
  std::vector<uint8_t> blob = good;
  const std::size_t last = knots + 8 * kPlanKnotBytes;
  PutU32(blob, last, 1);
  Reseal(blob);
  PlanError error;
  EXPECT_EQ(OpenBlob(blob, &error).code(), StatusCode::kCorruptData);
  EXPECT_EQ(error.field, PlanField::kJoin);
  EXPECT_EQ(error.move, 1u);
}

}  // namespace
}  // namespace glidepath::host
