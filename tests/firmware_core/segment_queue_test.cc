// segment_queue: ring semantics, and a two-thread stress test with real segments.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

#include "glidepath/segment/segment.h"
#include "glidepath/segment_queue/segment_queue.h"
#include "under_emulation.h"

namespace glidepath {
namespace {

TEST(SegmentQueue, FifoFullAndEmpty) {
  SegmentQueue<int, 4> q;
  EXPECT_EQ(q.capacity(), 4u);
  int out = 0;
  EXPECT_EQ(q.TryPop(out), Status::Empty());
  EXPECT_EQ(q.Peek().status(), Status::Empty());
  EXPECT_EQ(q.DiscardFront(), Status::Empty());
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.TryPush(i).ok());
  EXPECT_EQ(q.TryPush(99), Status::Full());
  EXPECT_EQ(q.TryReserve().status(), Status::Full());
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(**q.Peek(), 0);
  ASSERT_TRUE(q.TryPop(out).ok());
  EXPECT_EQ(out, 0);
  EXPECT_TRUE(q.TryPush(4).ok());
  for (int want = 1; want <= 4; ++want) {
    ASSERT_TRUE(q.TryPop(out).ok());
    EXPECT_EQ(out, want);
  }
  EXPECT_EQ(q.size(), 0u);
}

TEST(SegmentQueue, ReserveCommitAndDiscardAll) {
  SegmentQueue<int, 2> q;
  Result<int*> slot = q.TryReserve();
  ASSERT_TRUE(slot.ok());
  **slot = 7;
  EXPECT_EQ(q.size(), 0u);  // not visible before Commit
  q.Commit();
  EXPECT_EQ(**q.Peek(), 7);
  EXPECT_TRUE(q.TryPush(8).ok());
  q.DiscardAll();
  EXPECT_EQ(q.size(), 0u);
  EXPECT_EQ(q.Peek().status(), Status::Empty());
  EXPECT_TRUE(q.TryPush(9).ok());
  EXPECT_EQ(**q.Peek(), 9);
}

// A pool of distinct, valid 3-axis segments; each pushed copy carries its sequence number in
// `tag` and the pool entry tag % kPool, so the consumer can tell a lost, doubled, reordered or
// torn segment.
constexpr int kPool = 64;
std::vector<Segment<3>> MakePool() {
  std::vector<Segment<3>> pool(kPool);
  std::mt19937_64 rng(41001);
  for (int i = 0; i < kPool; ++i) {
    Segment<3>& s = pool[static_cast<size_t>(i)];
    s.ticks = 1 + static_cast<uint32_t>(rng() % 500);
    s.axis_count = 3;
    for (int a = 0; a < 3; ++a) {
      const int64_t p0 = static_cast<int64_t>(rng() >> 24) - (int64_t{1} << 39);
      s.axes[a] = *AxisCubic::FromDifferences(PositionQ32_32::FromRaw(p0),
                                              static_cast<int64_t>(rng() >> 40) - (int64_t{1} << 23),
                                              static_cast<int64_t>(rng() >> 50), -1, s.ticks);
    }
  }
  return pool;
}

bool SameAxes(const Segment<3>& a, const Segment<3>& b) {
  for (int i = 0; i < 3; ++i) {
    if (a.axes[i].d1() != b.axes[i].d1() || a.axes[i].d2() != b.axes[i].d2() ||
        a.axes[i].d3() != b.axes[i].d3() || a.axes[i].start_position() != b.axes[i].start_position() ||
        a.axes[i].end_position() != b.axes[i].end_position()) {
      return false;
    }
  }
  return a.ticks == b.ticks && a.axis_count == b.axis_count;
}

TEST(SegmentQueue, TwoThreadStressLosesDuplicatesAndReordersNothing) {
  if (testing::kUnderEmulation) GTEST_SKIP() << "two spinning threads stall under qemu-user; run natively";
  constexpr uint32_t kItems = 2000000;
  const std::vector<Segment<3>> pool = MakePool();
  static SegmentQueue<Segment<3>, 256> q;  // ~40 KB: static keeps it off the test's stack
  std::atomic<bool> producer_done{false};
  std::thread producer([&] {
    Segment<3> s;
    for (uint32_t i = 0; i < kItems;) {
      s = pool[i % kPool];
      s.tag = i;
      if (q.TryPush(s).ok()) {
        ++i;
      } else {
        std::this_thread::yield();
      }
    }
    producer_done.store(true);
  });
  uint32_t expected = 0;
  uint64_t empty_polls = 0;
  Segment<3> got;
  bool ok = true;
  while (expected < kItems) {
    if (!q.TryPop(got).ok()) {
      ++empty_polls;
      std::this_thread::yield();
      continue;
    }
    if (got.tag != expected || !SameAxes(got, pool[expected % kPool])) {
      ok = false;
      break;
    }
    ++expected;
  }
  producer.join();
  EXPECT_TRUE(ok) << "at item " << expected << " got tag " << got.tag;
  EXPECT_EQ(expected, kItems);
  EXPECT_TRUE(producer_done.load());
  EXPECT_EQ(q.Peek().status(), Status::Empty());
}

}  // namespace
}  // namespace glidepath
