// planner/ under the core's own warnings: a plan blob written byte by byte (one straight move of
// one axis, then a dwell with a trigger pulse), validated and streamed by a firmware-sized runner.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "glidepath/plan/crc32.h"
#include "glidepath/plan/plan_format.h"
#include "glidepath/planner/plan_runner.h"

namespace glidepath {
namespace {

class Bytes {
 public:
  void U8(uint32_t v) { data.push_back(static_cast<uint8_t>(v)); }
  void U16(uint32_t v) { Put(v, 2); }
  void U32(uint64_t v) { Put(v, 4); }
  void U64(uint64_t v) { Put(v, 8); }
  void I64(int64_t v) { U64(static_cast<uint64_t>(v)); }
  void Seal() {
    const uint32_t total = static_cast<uint32_t>(data.size() + 4);
    for (int i = 0; i < 4; ++i) data[8 + static_cast<size_t>(i)] = static_cast<uint8_t>(total >> (8 * i));
    U32(Crc32::Of(Span<const uint8_t>(data.data(), data.size())));
  }
  std::vector<uint8_t> data;

 private:
  void Put(uint64_t v, int width) {
    for (int i = 0; i < width; ++i) data.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
};

// From 0 to 1000 counts in 100 ticks at constant speed, cut into 25 + 25 + 50 ticks; then a dwell
// of 10 ticks whose first 4 carry the trigger pulse.
std::vector<uint8_t> StraightPlan() {
  Bytes b;
  for (char c : {'G', 'P', 'L', 'N'}) b.U8(static_cast<uint8_t>(c));
  b.U16(kPlanVersion);
  b.U16(kPlanHeaderBytes);
  b.U32(0);        // total bytes, sealed below
  b.U32(1000);     // Hz
  b.U32(1);        // moves
  b.U8(1);         // axes
  b.U8(0);
  b.U16(0);
  b.U64(1 + 100 + 10);
  b.U32(1);  // max pieces
  b.U32(1);  // max spans
  b.U32(2);  // max entries
  b.U32(0);
  // Axis: unlimited.
  b.U32(0x80000000u);
  b.U32(0x7FFFFFFFu);
  b.I64(0);
  b.I64(0);
  // Move.
  const uint64_t record = kPlanMoveHeaderBytes + kPlanCurveRecordBytes + kPlanSpanRecordBytes +
                          2 * kPlanEntryRecordBytes + kPlanProfilePieceBytes + 2 * kPlanRunBytes;
  b.U32(record);
  b.U32(100);  // ticks
  b.U32(10);   // dwell
  b.U32(4);    // trigger
  b.U32(1);    // pieces
  b.U32(1);    // spans
  b.U32(2);    // entries
  b.U32(2);    // runs
  b.U8(static_cast<uint8_t>(ProfileType::kConstant));
  b.U8(0);
  b.U16(1);
  b.U32(0);
  b.I64(0);                        // a
  b.I64(0);                        // b
  b.I64(int64_t{1000} << 24);      // c: 1000 counts per unit u
  b.I64(0);                        // d
  b.U32(0);                        // span: piece
  b.U32(0);                        // first entry
  b.U32(1);                        // intervals
  b.U32(0);                        // s begin
  b.U32(uint32_t{1} << 30);        // s end
  b.U32(0);
  b.U64(uint64_t{1} << 33);        // index scale: 1 * 2^63 / 2^30
  b.U64(uint64_t{1} << 62);        // interval width
  b.U32(0);                        // entry 0: u = 0
  b.U32(0);
  b.I64(int64_t{1} << 32);         // du/ds = 1
  b.U32(uint32_t{1} << 30);        // entry 1: u = 1
  b.U32(0);
  b.I64(int64_t{1} << 32);
  b.U32(0);                        // profile piece: tau start 0
  b.U8(static_cast<uint8_t>(PieceShape::kCubic));
  b.U8(0);
  b.U8(0);
  b.U8(0);
  b.I64(int64_t{1} << 32);         // inverse width: 2^62 / 2^30
  b.I64(0);                        // s = x
  b.I64(int64_t{1} << 40);
  b.I64(0);
  b.I64(0);
  b.U32(25);  // runs: 2 x 25, 1 x 50
  b.U32(2);
  b.U32(50);
  b.U32(1);
  b.Seal();
  return b.data;
}

TEST(PlanRunner, StreamsAHandWrittenPlan) {
  const std::vector<uint8_t> blob = StraightPlan();
  PlanRunner<1, 4> runner;
  PlanError error;
  ASSERT_TRUE(runner.Load(Span<const uint8_t>(blob.data(), blob.size()), &error).ok()) << PlanFieldName(error.field);
  EXPECT_EQ(runner.last_tick(), 110u);
  AxisSetpoint out[1];
  int pulses = 0;
  for (uint64_t t = 0; t <= runner.last_tick(); ++t) {
    ASSERT_TRUE(runner.Fill().ok());
    const TickInfo info = runner.Tick(Span<AxisSetpoint>(out, 1));
    ASSERT_EQ(info.tick, t);
    const int32_t expected = t <= 100 ? static_cast<int32_t>(10 * t) : 1000;
    ASSERT_EQ(out[0].position, expected) << t;
    if (info.trigger) {
      ++pulses;
      EXPECT_TRUE(t >= 101 && t <= 104) << t;
    }
    EXPECT_EQ(info.state == RunState::kFinished, t == runner.last_tick()) << t;
  }
  EXPECT_EQ(pulses, 4);
  EXPECT_EQ(runner.interpolator().underrun_events(), 0u);
  EXPECT_EQ(runner.PlanStep(), Status::Empty());
}

// Every record stays in the blob: one move's RAM is its views and ends, far below one move's
// records (a six-axis curve piece alone is 192 bytes, a table entry 16), and the runner's size
// does not depend on the plan at all (it has no capacity for pieces, spans or entries).
// A stop ends the plan: after the stop is acknowledged the planner does not go on from where
// the stop left the axes (its next segment would start there at speed), until Load() again.
TEST(PlanRunner, EndsThePlanAtAStop) {
  const std::vector<uint8_t> blob = StraightPlan();
  PlanRunner<1, 4> runner;
  ASSERT_TRUE(runner.Load(Span<const uint8_t>(blob.data(), blob.size())).ok());
  AxisSetpoint out[1];
  for (int t = 0; t <= 30; ++t) {
    ASSERT_TRUE(runner.Fill().ok());
    runner.Tick(out);
  }
  const AccelQ32_32 limit[1] = {AccelQ32_32::FromRaw(int64_t{1} << 30)};
  ASSERT_TRUE(runner.interpolator().RequestStop(Span<const AccelQ32_32>(limit, 1)).ok());
  EXPECT_EQ(runner.PlanStep(), Status::Unavailable());
  while (runner.Tick(out).state != RunState::kStopped) {
  }
  PositionQ32_32 rest[1];
  ASSERT_TRUE(runner.interpolator().AcknowledgeStop(Span<PositionQ32_32>(rest, 1)).ok());
  EXPECT_EQ(runner.PlanStep(), Status::Unavailable());
  EXPECT_EQ(runner.planner_status(), Status::Unavailable());
  EXPECT_EQ(runner.Tick(out).state, RunState::kStopped);
  ASSERT_TRUE(runner.Load(Span<const uint8_t>(blob.data(), blob.size())).ok());
  EXPECT_TRUE(runner.PlanStep().ok());
}

TEST(PlanRunner, KeepsNoMoveRecordsInRam) {
  // On the Cortex-M (32-bit pointers) the bounds are 2048 and 1024 bytes, static_assert'd in
  // toolchain/baremetal/plan_firmware.cc; a 64-bit host's pointers and sizes make six axes 2144
  // (2040 on the Cortex-M4). No copy of a move's records, of its start and end or of the axis
  // records: MoveStorage is views and timing only.
  constexpr bool kIlp32 = sizeof(void*) == 4;
  EXPECT_LE(sizeof(PlanRunner<6, 16>), kIlp32 ? 2048u : 2144u);
  EXPECT_LE(sizeof(PlanRunner<1, 16>), 1024u);
  EXPECT_LE(sizeof(MoveStorage), kIlp32 ? 104u : 168u);
}

TEST(PlanRunner, RefusesAHeaderItsMovesContradict) {
  // A header that claims three table entries in its largest move, resealed: the records are read
  // in place, so no buffer limits it, but the moves have two.
  std::vector<uint8_t> blob = StraightPlan();
  blob[40] = 3;
  const uint32_t crc = Crc32::Of(Span<const uint8_t>(blob.data(), blob.size() - 4));
  for (size_t i = 0; i < 4; ++i) blob[blob.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
  PlanRunner<1, 4> runner;
  PlanError error;
  EXPECT_EQ(runner.Load(Span<const uint8_t>(blob.data(), blob.size()), &error), Status::CorruptData());
  EXPECT_EQ(error.field, PlanField::kTotals);
  EXPECT_EQ(error.byte_offset, 40u);
  blob[blob.size() - 1] ^= 1;
  EXPECT_EQ(runner.Load(Span<const uint8_t>(blob.data(), blob.size()), &error), Status::CorruptData());
  EXPECT_EQ(error.field, PlanField::kChecksum);
}

}  // namespace
}  // namespace glidepath
