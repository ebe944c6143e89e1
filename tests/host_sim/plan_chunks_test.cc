// A plan streamed in checked chunks through a bounded buffer (ChunkStream, PlanRunner::LoadStream):
// the whole-blob runner's stream bit for bit, a late link held as an underrun, every chunk fault.
#include "glidepath/host/planner/plan_chunks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/plan/chunk_stream.h"
#include "glidepath/planner/plan_runner.h"
#include "plan_blob_helpers.h"

namespace glidepath::host {
namespace {

using Runner = PlanRunner<2, 8>;  // a small firmware's capacities
constexpr size_t kBufferBytes = 1024;

// The link: the chunk bytes handed out `per_read` at a time (so headers and payloads arrive in
// pieces), nothing past `limit` (a late link), and the end (kEmpty) once all are read.
class ScriptedLink final : public ChunkLink {
 public:
  ScriptedLink(std::vector<uint8_t> bytes, size_t per_read)
      : bytes_(std::move(bytes)), per_read_(per_read) {}
  Status Read(uint8_t* out, size_t max, size_t* got) override {
    if (at_ == bytes_.size()) return ends ? Status::Empty() : Status::Ok();
    const size_t n =
        std::min({max, per_read_, std::min(limit, bytes_.size()) - std::min(limit, at_)});
    std::copy(bytes_.begin() + static_cast<std::ptrdiff_t>(at_),
              bytes_.begin() + static_cast<std::ptrdiff_t>(at_ + n), out);
    at_ += n;
    *got = n;
    return Status::Ok();
  }
  size_t limit = SIZE_MAX;
  bool ends = true;
  size_t delivered() const { return at_; }

 private:
  std::vector<uint8_t> bytes_;
  size_t per_read_;
  size_t at_ = 0;
};

// Eased straight moves between changing targets, each followed by a dwell: two axes at 1 kHz.
std::vector<uint8_t> EasedPlan(uint32_t moves, uint32_t ticks, uint32_t dwell) {
  PlanContents plan;
  plan.tick_hz = 1000;
  plan.axes = {PlanAxis{}, PlanAxis{}};
  std::vector<double> at = {0, 0};
  for (uint32_t m = 0; m < moves; ++m) {
    const std::vector<double> to = {std::round(20000 * std::sin(0.7 * m)),
                                    std::round(-9000 * std::cos(1.3 * m))};
    EncodedMove move =
        testing::StraightMove(at, to, ticks, 16 + m % 7, dwell, m % 5 == 0 ? dwell / 4 : 0);
    const ProfileDesc profile = EncodeProfile(Profile::Ease(0.25, 0.75, ticks / 1000.0));
    move.profile_type = static_cast<ProfileType>(profile.type);
    move.profile_pieces.assign(profile.pieces, profile.pieces + profile.piece_count);
    plan.moves.push_back(move);
    at = to;
  }
  return EncodePlan(plan);
}

// What a run gave: the hash of its setpoints (underrun ticks left out when asked), the ticks,
// and what stopped it.
struct Ran {
  uint64_t hash = 0;
  uint64_t ticks = 0;
  uint64_t underrun_ticks = 0;
  uint32_t underrun_events = 0;
  bool finished = false;
  Status failure;  // the first failure of Fill() (kUnavailable is not one)
  uint64_t failure_tick = 0;
  bool held_after_failure =
      true;  // every tick after the failure once dry: same position, velocity 0
  std::vector<int32_t> positions;  // axis 0, per tick (when kept)
};

// A firmware's loop: the planner stage before each tick; `each_tick` plays the link's timing.
template <typename EachTick>
Ran RunLoop(Runner& runner, uint64_t max_ticks, bool skip_underrun, bool keep_positions,
            EachTick each_tick) {
  Ran ran;
  Fnv1a64 hash;
  AxisSetpoint out[2];
  int32_t held[2] = {0, 0};
  bool dry_after_failure = false;
  for (uint64_t t = 0; t < max_ticks; ++t) {
    each_tick(t);
    const Status filled = runner.Fill();
    if (!filled.ok() && filled != Status::Unavailable() && ran.failure.ok()) {
      ran.failure = filled;
      ran.failure_tick = t;
    }
    const TickInfo info = runner.Tick(Span<AxisSetpoint>(out, runner.axis_count()));
    if (info.state == RunState::kUnderrun && !ran.failure.ok()) {
      if (!dry_after_failure) held[0] = out[0].position, held[1] = out[1].position;
      dry_after_failure = true;
    }
    if (dry_after_failure) {
      for (uint32_t a = 0; a < runner.axis_count(); ++a) {
        if (out[a].position != held[a] || out[a].velocity.raw() != 0)
          ran.held_after_failure = false;
      }
    }
    if (keep_positions) ran.positions.push_back(out[0].position);
    if (!(skip_underrun && info.state == RunState::kUnderrun)) {
      for (uint32_t a = 0; a < runner.axis_count(); ++a) hash.UpdateInt32(out[a].position);
    }
    ++ran.ticks;
    if (info.state == RunState::kFinished && info.tick >= runner.last_tick()) {
      ran.finished = true;
      break;
    }
  }
  ran.hash = hash.value();
  ran.underrun_ticks = runner.interpolator().underrun_ticks();
  ran.underrun_events = runner.interpolator().underrun_events();
  return ran;
}

Ran RunWhole(const std::vector<uint8_t>& blob, bool keep_positions = false) {
  auto runner = std::make_unique<Runner>();
  EXPECT_TRUE(runner->Load(Span<const uint8_t>(blob.data(), blob.size())).ok());
  return RunLoop(*runner, runner->last_tick() + 2, false, keep_positions, [](uint64_t) {});
}

// A streamed run: LoadStream retried until the header and first move are in.
struct Streamed {
  std::vector<uint8_t> buffer = std::vector<uint8_t>(kBufferBytes);
  ScriptedLink link;
  ChunkStream stream;
  std::unique_ptr<Runner> runner = std::make_unique<Runner>();
  Streamed(std::vector<uint8_t> chunks, size_t per_read, size_t buffer_bytes = kBufferBytes)
      : buffer(buffer_bytes),
        link(std::move(chunks), per_read),
        stream(Span<uint8_t>(buffer.data(), buffer.size()), link) {}
  Status Load(PlanError* error = nullptr) {
    for (int tries = 0; tries < 10000; ++tries) {
      const Status loaded = runner->LoadStream(stream, error);
      if (loaded != Status::Unavailable()) return loaded;
    }
    return Status::Unavailable();
  }
};

std::vector<uint8_t> ChunkHeaderAt(const std::vector<uint8_t>& chunks, size_t index, size_t* at) {
  size_t offset = 0;
  for (size_t i = 0; i < index; ++i)
    offset += kChunkHeaderBytes + (chunks[offset + 8] | chunks[offset + 9] << 8);
  *at = offset;
  return std::vector<uint8_t>(
      chunks.begin() + static_cast<std::ptrdiff_t>(offset),
      chunks.begin() + static_cast<std::ptrdiff_t>(offset + kChunkHeaderBytes));
}

TEST(PlanChunks, AnHourThroughAOneKiBBufferGivesTheWholeBlobsStream) {
  // 1800 moves of 1.5 s, each with a 0.5 s dwell: one hour at 1 kHz, 580 times the buffer.
  const std::vector<uint8_t> blob = EasedPlan(1800, 1500, 500);
  const std::vector<uint8_t> chunks = ChunkPlan(blob, 256);
  ASSERT_GT(blob.size(), 580 * kBufferBytes);
  const Ran whole = RunWhole(blob);
  ASSERT_TRUE(whole.finished);
  EXPECT_EQ(whole.ticks, 3600u * 1000 + 1);

  Streamed s(chunks, 61);
  ASSERT_TRUE(s.Load().ok());
  const Ran streamed = RunLoop(*s.runner, whole.ticks + 1, false, false, [](uint64_t) {});
  EXPECT_TRUE(streamed.failure.ok()) << streamed.failure.name();
  EXPECT_TRUE(streamed.finished);
  EXPECT_EQ(streamed.ticks, whole.ticks);
  EXPECT_EQ(streamed.underrun_ticks, 0u);
  EXPECT_EQ(streamed.hash, whole.hash);
  EXPECT_EQ(s.stream.chunks(), (blob.size() + 255) / 256);
  EXPECT_EQ(s.stream.fault(), ChunkFault::kNone);
}

TEST(PlanChunks, ALateLinkUnderrunsHoldsAndResumesOnTheSameStream) {
  const std::vector<uint8_t> blob = EasedPlan(40, 800, 200);
  const Ran whole = RunWhole(blob);
  Streamed s(ChunkPlan(blob, 128), 1000);
  // LoadStream waits for the header, then the axes, then the first move (chunks of 144 bytes).
  for (const size_t limit : {60, 200, 400}) {
    s.link.limit = limit;
    EXPECT_EQ(s.runner->LoadStream(s.stream), Status::Unavailable()) << limit;
  }
  s.link.limit = 6000;  // the link stalls after 6000 bytes, for 8 s: longer than the buffer holds
  ASSERT_TRUE(s.runner->LoadStream(s.stream).ok());
  bool stalled = false;
  uint64_t stalled_at = 0;
  const Ran streamed = RunLoop(*s.runner, whole.ticks + 20000, true, false, [&](uint64_t t) {
    if (!stalled && s.link.delivered() == 6000) stalled = true, stalled_at = t;
    if (stalled && t == stalled_at + 8000) s.link.limit = SIZE_MAX;
  });
  EXPECT_TRUE(streamed.failure.ok()) << streamed.failure.name();
  EXPECT_TRUE(streamed.finished);
  EXPECT_EQ(streamed.underrun_events, 1u);
  EXPECT_GT(streamed.underrun_ticks, 1000u);
  EXPECT_EQ(streamed.ticks, whole.ticks + streamed.underrun_ticks);
  // Without the held ticks, the stream is the whole blob's: the program resumed where it stood.
  EXPECT_EQ(streamed.hash, whole.hash);
}

// Runs the chunks until the runner fails; checks that it stopped on a fault and held still.
Ran RunToFault(std::vector<uint8_t> chunks, const std::vector<uint8_t>& blob, ChunkFault fault,
               Streamed** keep) {
  static std::unique_ptr<Streamed> s;
  s = std::make_unique<Streamed>(std::move(chunks), 97);
  *keep = s.get();
  EXPECT_TRUE(s->Load().ok());
  const Ran whole = RunWhole(blob, true);
  const Ran ran = RunLoop(*s->runner, whole.ticks + 2000, false, true, [](uint64_t) {});
  EXPECT_FALSE(ran.finished);
  EXPECT_EQ(ran.failure, Status::CorruptData());
  EXPECT_EQ(s->stream.fault(), fault) << ChunkFaultName(s->stream.fault());
  EXPECT_EQ(s->runner->planner_status(), Status::CorruptData());
  EXPECT_EQ(s->runner->PlanStep(), Status::CorruptData());  // nothing more is planned
  EXPECT_TRUE(ran.held_after_failure);
  // Up to the fault every setpoint was the plan's; then the axes held where the good bytes ended.
  size_t same = 0;
  const size_t common = std::min(ran.positions.size(), whole.positions.size());
  while (same < common && ran.positions[same] == whole.positions[same]) ++same;
  EXPECT_GT(same, ran.failure_tick);
  for (size_t t = same; t < ran.positions.size(); ++t)
    EXPECT_EQ(ran.positions[t], ran.positions[same - 1]);
  return ran;
}

TEST(PlanChunks, ACorruptedChunkIsACrcFaultAndTheRunnerHolds) {
  const std::vector<uint8_t> blob = EasedPlan(30, 600, 100);
  std::vector<uint8_t> chunks = ChunkPlan(blob, 200);
  size_t at = 0;
  ChunkHeaderAt(chunks, 20, &at);
  chunks[at + kChunkHeaderBytes + 77] ^= 0x10;
  Streamed* s = nullptr;
  RunToFault(chunks, blob, ChunkFault::kCrc, &s);
  EXPECT_EQ(s->stream.fault_offset(), 20u * 200);
  EXPECT_EQ(s->stream.chunks(), 20u);
}

TEST(PlanChunks, AShortChunkIsACrcFaultMidStreamAndTruncatedAtTheEnd) {
  const std::vector<uint8_t> blob = EasedPlan(30, 600, 100);
  const std::vector<uint8_t> chunks = ChunkPlan(blob, 200);
  size_t at = 0;
  ChunkHeaderAt(chunks, 12, &at);
  std::vector<uint8_t> cut = chunks;  // chunk 12 loses 9 bytes of its payload; the rest follows
  cut.erase(cut.begin() + static_cast<std::ptrdiff_t>(at + kChunkHeaderBytes + 50),
            cut.begin() + static_cast<std::ptrdiff_t>(at + kChunkHeaderBytes + 59));
  Streamed* s = nullptr;
  RunToFault(cut, blob, ChunkFault::kCrc, &s);
  EXPECT_EQ(s->stream.fault_offset(), 12u * 200);

  // The link ends inside the last chunk: the last move never starts.
  std::vector<uint8_t> ended(chunks.begin(), chunks.end() - 30);
  const Ran ran = RunToFault(ended, blob, ChunkFault::kTruncated, &s);
  EXPECT_EQ(s->runner->interpolator().state(), RunState::kUnderrun);
  EXPECT_LT(ran.failure_tick, RunWhole(blob).ticks - 600);

  // ... or between chunks, before the plan's end.
  ChunkHeaderAt(chunks, 25, &at);
  RunToFault(std::vector<uint8_t>(chunks.begin(), chunks.begin() + static_cast<std::ptrdiff_t>(at)),
             blob, ChunkFault::kTruncated, &s);
}

TEST(PlanChunks, ABadLengthALostChunkOrLostFramingIsRefused) {
  const std::vector<uint8_t> blob = EasedPlan(30, 600, 100);
  const std::vector<uint8_t> chunks = ChunkPlan(blob, 200);
  size_t at = 0;
  ChunkHeaderAt(chunks, 15, &at);
  Streamed* s = nullptr;
  for (const uint16_t length : {uint16_t{0}, uint16_t{kBufferBytes + 1}}) {
    std::vector<uint8_t> bad = chunks;
    bad[at + 8] = static_cast<uint8_t>(length);
    bad[at + 9] = static_cast<uint8_t>(length >> 8);
    RunToFault(bad, blob, ChunkFault::kLength, &s);
    EXPECT_EQ(s->stream.fault_offset(), 15u * 200);
  }
  size_t next = 0;
  ChunkHeaderAt(chunks, 16, &next);
  std::vector<uint8_t> lost = chunks;  // chunk 15 never arrives
  lost.erase(lost.begin() + static_cast<std::ptrdiff_t>(at),
             lost.begin() + static_cast<std::ptrdiff_t>(next));
  RunToFault(lost, blob, ChunkFault::kOffset, &s);
  std::vector<uint8_t> framing = chunks;
  framing[at + 1] = 'X';
  RunToFault(framing, blob, ChunkFault::kMagic, &s);
  std::vector<uint8_t> flags = chunks;
  flags[at + 11] = 0x80;
  RunToFault(flags, blob, ChunkFault::kMagic, &s);
}

TEST(PlanChunks, APlanWhoseOwnCrcFailsStopsBeforeItsLastMove) {
  std::vector<uint8_t> blob = EasedPlan(8, 600, 100);
  blob[blob.size() - 1] ^= 1;  // chunked as it is: every chunk checks, the plan does not
  Streamed s(ChunkPlan(blob, 200), 97);
  ASSERT_TRUE(s.Load().ok());
  blob[blob.size() - 1] ^= 1;
  const Ran whole = RunWhole(blob);
  const Ran ran = RunLoop(*s.runner, whole.ticks + 2000, false, false, [](uint64_t) {});
  EXPECT_EQ(ran.failure, Status::CorruptData());
  EXPECT_EQ(s.stream.fault(), ChunkFault::kNone);
  EXPECT_FALSE(ran.finished);
  EXPECT_TRUE(ran.held_after_failure);
  EXPECT_LT(ran.failure_tick, whole.ticks - 600);  // found as the last move begins
}

TEST(PlanChunks, AMoveThatCannotFitTheBufferIsRefusedAsOutOfRange) {
  // The second move carries 200 runs (1.6 KB): more than the 1 KiB buffer.
  PlanContents plan;
  plan.tick_hz = 1000;
  plan.axes = {PlanAxis{}, PlanAxis{}};
  plan.moves.push_back(testing::StraightMove({0, 0}, {100, 100}, 64, 16));
  EncodedMove big = testing::StraightMove({100, 100}, {0, 50}, 300, 16);
  big.runs.clear();
  for (int i = 0; i < 200; ++i) big.runs.push_back(PlanRun{i % 2 == 0 ? 1u : 2u, 1});
  plan.moves.push_back(big);
  const std::vector<uint8_t> blob = EncodePlan(plan);
  Streamed s(ChunkPlan(blob, 128), 97);
  ASSERT_TRUE(s.Load().ok());
  const Ran ran = RunLoop(*s.runner, 1000, false, false, [](uint64_t) {});
  EXPECT_EQ(ran.failure, Status::OutOfRange());
  EXPECT_EQ(s.stream.fault(), ChunkFault::kNone);
  EXPECT_TRUE(ran.held_after_failure);

  // As the first move, LoadStream refuses it and names the capacity.
  plan.moves.erase(plan.moves.begin());
  const std::vector<uint8_t> first = EncodePlan(plan);
  Streamed t(ChunkPlan(first, 128), 97);
  EXPECT_EQ(t.Load(), Status::OutOfRange());
  // A buffer that holds it runs it.
  Streamed u(ChunkPlan(first, 128), 97, 2048);
  ASSERT_TRUE(u.Load().ok());
  EXPECT_TRUE(RunLoop(*u.runner, 1000, false, false, [](uint64_t) {}).finished);
}

TEST(PlanChunks, ABadHeaderIsRefusedByLoadStream) {
  std::vector<uint8_t> blob = EasedPlan(3, 600, 100);
  blob[4] = 9;  // version
  testing::Reseal(blob);
  Streamed s(ChunkPlan(blob, 64), 97);
  PlanError error;
  EXPECT_EQ(s.Load(&error), Status::CorruptData());
  EXPECT_EQ(error.field, PlanField::kVersion);
}

}  // namespace
}  // namespace glidepath::host
