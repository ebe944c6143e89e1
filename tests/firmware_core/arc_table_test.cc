// ArcTable: lookups reproduce cubic u(s) exactly, spans and hints, the inverse, and validation.
#include <gtest/gtest.h>

#include <stdint.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "glidepath/arclength/arc_table.h"

namespace glidepath {
namespace {

constexpr double kOne = 1073741824.0;  // 2^30

struct SpanSpec {
  uint32_t piece;
  int32_t s_begin, s_end;
  uint32_t intervals;
  std::function<double(double)> u;      // piece u at normalized s
  std::function<double(double)> du_ds;  // its derivative
};

struct Table {
  std::vector<ArcTableSpanDesc> spans;
  std::vector<ArcTableEntry> entries;
  Span<const ArcTableSpanDesc> span_view() const { return {spans.data(), spans.size()}; }
  Span<const ArcTableEntry> entry_view() const { return {entries.data(), entries.size()}; }
};

Table Build(const std::vector<SpanSpec>& specs) {
  Table t;
  for (const SpanSpec& spec : specs) {
    ArcTableSpanDesc span{};
    const unsigned __int128 w = static_cast<unsigned __int128>(spec.s_end - spec.s_begin);
    span.piece = spec.piece;
    span.first_entry = static_cast<uint32_t>(t.entries.size());
    span.interval_count = spec.intervals;
    span.s_begin = spec.s_begin;
    span.s_end = spec.s_end;
    span.index_scale = static_cast<uint64_t>(((static_cast<unsigned __int128>(spec.intervals) << 63) + w / 2) / w);
    span.interval_width = static_cast<uint64_t>(((w << 32) + spec.intervals / 2) / spec.intervals);
    for (uint32_t k = 0; k <= spec.intervals; ++k) {
      const double s = (spec.s_begin + static_cast<double>(spec.s_end - spec.s_begin) * k / spec.intervals) / kOne;
      ArcTableEntry e{};
      e.u = static_cast<int32_t>(std::llround(spec.u(s) * kOne));
      e.du_ds = static_cast<int64_t>(std::llround(spec.du_ds(s) * 4294967296.0));
      t.entries.push_back(e);
    }
    t.spans.push_back(span);
  }
  return t;
}

// One piece, u(s) = (s + s^2) / 2: a cubic (in fact quadratic) that Hermite reproduces exactly.
Table Quadratic(uint32_t intervals) {
  return Build({{0, 0, int32_t{1} << 30, intervals, [](double s) { return 0.5 * (s + s * s); },
                 [](double s) { return 0.5 + s; }}});
}

// Two pieces, each traversed linearly: u = 2s on [0, 1/2), then u = 2s - 1.
Table TwoPieces() {
  return Build({{0, 0, int32_t{1} << 29, 4, [](double s) { return 2 * s; }, [](double) { return 2.0; }},
                {1, int32_t{1} << 29, int32_t{1} << 30, 4, [](double s) { return 2 * s - 1; },
                 [](double) { return 2.0; }}});
}

TEST(ArcTable, ReproducesACubicUOfS) {
  const Table t = Quadratic(7);
  const ArcTable table = *ArcTable::Create(t.span_view(), t.entry_view(), 1);
  std::mt19937 rng(11);
  uint32_t hint = 0;
  for (int i = 0; i < 10000; ++i) {
    const int32_t s_raw = static_cast<int32_t>(rng() % ((1u << 30) + 1));
    const Result<ArcPoint> p = table.Lookup(UnitQ2_30::FromRaw(s_raw), &hint);
    ASSERT_TRUE(p.ok());
    const double s = s_raw / kOne;
    EXPECT_EQ(p->piece, 0u);
    EXPECT_NEAR(p->u.raw() / kOne, 0.5 * (s + s * s), 2.5 / kOne);
    EXPECT_NEAR(static_cast<double>(p->du_ds.raw()) / 4294967296.0, 0.5 + s, 1e-7);
  }
}

TEST(ArcTable, EndsAndPieceJunctions) {
  const Table t = TwoPieces();
  const ArcTable table = *ArcTable::Create(t.span_view(), t.entry_view(), 2);
  Result<ArcPoint> p = table.Lookup(UnitQ2_30::FromRaw(0));
  EXPECT_EQ(p->piece, 0u);
  EXPECT_EQ(p->u.raw(), 0);
  p = table.Lookup(UnitQ2_30::FromRaw(int32_t{1} << 30));
  EXPECT_EQ(p->piece, 1u);
  EXPECT_EQ(p->u.raw(), int32_t{1} << 30);
  p = table.Lookup(UnitQ2_30::FromRaw((int32_t{1} << 29) - 1));
  EXPECT_EQ(p->piece, 0u);
  EXPECT_NEAR(p->u.raw(), (int32_t{1} << 30) - 2, 1);
  p = table.Lookup(UnitQ2_30::FromRaw((int32_t{1} << 29) + 1));
  EXPECT_EQ(p->piece, 1u);
  EXPECT_NEAR(p->u.raw(), 2, 1);
  EXPECT_NEAR(static_cast<double>(p->du_ds.raw()) / 4294967296.0, 2.0, 1e-8);
  EXPECT_EQ(table.Lookup(UnitQ2_30::FromRaw(-1)).status(), Status::InvalidArgument());
  EXPECT_EQ(table.Lookup(UnitQ2_30::FromRaw((int32_t{1} << 30) + 1)).status(), Status::InvalidArgument());
}

TEST(ArcTable, HintFollowsAndRecovers) {
  const Table t = TwoPieces();
  const ArcTable table = *ArcTable::Create(t.span_view(), t.entry_view(), 2);
  uint32_t hint = 0;
  ASSERT_TRUE(table.Lookup(UnitQ2_30::FromRaw(1000), &hint).ok());
  EXPECT_EQ(hint, 0u);
  ASSERT_TRUE(table.Lookup(UnitQ2_30::FromRaw((int32_t{1} << 29) + 1000), &hint).ok());
  EXPECT_EQ(hint, 1u);
  hint = 7;  // stale or wrong: falls back to the search
  const Result<ArcPoint> p = table.Lookup(UnitQ2_30::FromRaw(5), &hint);
  EXPECT_EQ(hint, 0u);
  EXPECT_EQ(p->piece, 0u);
}

TEST(ArcTable, InverseRoundTrips) {
  const Table t = Quadratic(5);
  const ArcTable table = *ArcTable::Create(t.span_view(), t.entry_view(), 1);
  std::mt19937 rng(12);
  for (int i = 0; i < 3000; ++i) {
    const int32_t s_raw = static_cast<int32_t>(rng() % ((1u << 30) + 1));
    const ArcPoint p = *table.Lookup(UnitQ2_30::FromRaw(s_raw));
    const Result<UnitQ2_30> back = table.ArcLengthAt(p.piece, p.u);
    ASSERT_TRUE(back.ok());
    // u is rounded to 2^-30, and ds/du <= 2 here: s comes back within a few units.
    EXPECT_NEAR(back->raw(), s_raw, 3);
  }
  const Table two = TwoPieces();
  const ArcTable split = *ArcTable::Create(two.span_view(), two.entry_view(), 2);
  EXPECT_EQ(split.ArcLengthAt(1, UnitQ2_30::FromRaw(int32_t{1} << 29))->raw(), 3 * (int32_t{1} << 28));
  EXPECT_EQ(split.ArcLengthAt(0, UnitQ2_30::FromRaw(int32_t{1} << 30))->raw(), int32_t{1} << 29);
  EXPECT_EQ(split.ArcLengthAt(2, UnitQ2_30::FromRaw(0)).status(), Status::OutOfRange());
  EXPECT_EQ(split.ArcLengthAt(0, UnitQ2_30::FromRaw(-5)).status(), Status::InvalidArgument());
}

TEST(ArcTable, RejectsCorruptTables) {
  const Table good = TwoPieces();
  ASSERT_EQ(ValidateArcTable(good.span_view(), good.entry_view(), 2), Status::Ok());
  const auto rejects = [](const Table& t, uint32_t pieces = 2) {
    return ValidateArcTable(t.span_view(), t.entry_view(), pieces) == Status::CorruptData();
  };
  Table t = good;
  EXPECT_TRUE(rejects(t, 1));  // piece index beyond the curve
  t = good;
  t.entries[2].u = t.entries[1].u - 1;  // u decreases
  EXPECT_TRUE(rejects(t));
  t = good;
  t.entries[2].du_ds *= 4;  // tangent past the monotone bound
  EXPECT_TRUE(rejects(t));
  t = good;
  t.entries[0].u = 1;  // does not start at u = 0
  EXPECT_TRUE(rejects(t));
  t = good;
  t.entries.back().u -= 1;  // does not end at u = 1
  EXPECT_TRUE(rejects(t));
  t = good;
  t.entries[4].u -= 8;  // the span leaving piece 0 (entry 4 is its last) ends short of u = 1
  EXPECT_TRUE(rejects(t));
  t = good;
  t.spans[1].piece = 0;  // same piece, but u restarts at 0
  EXPECT_TRUE(rejects(t));
  t = good;
  t.spans[1].first_entry += 1;  // entries not contiguous
  EXPECT_TRUE(rejects(t));
  t = good;
  t.entries.push_back(ArcTableEntry{});  // one entry too many
  EXPECT_TRUE(rejects(t));
  t = good;
  t.entries.pop_back();  // one too few
  EXPECT_TRUE(rejects(t));
  t = good;
  t.spans.erase(t.spans.begin());  // does not start at s = 0
  EXPECT_TRUE(rejects(t));
  t = good;
  t.spans.clear();
  EXPECT_TRUE(rejects(t));
  t = Build({{1, 0, int32_t{1} << 29, 2, [](double s) { return 2 * s; }, [](double) { return 2.0; }},
             {0, int32_t{1} << 29, int32_t{1} << 30, 2, [](double s) { return 2 * s - 1; }, [](double) { return 2.0; }}});
  EXPECT_TRUE(rejects(t));  // pieces out of order
  t = Build({{0, 0, int32_t{1} << 29, 2, [](double s) { return 2 * s; }, [](double) { return 2.0; }},
             {1, (int32_t{1} << 29) + 1, int32_t{1} << 30, 2, [](double s) { return 2 * s - 1; },
              [](double) { return 2.0; }}});
  EXPECT_TRUE(rejects(t));  // a gap in s
  EXPECT_EQ(ArcTable::Create(good.span_view(), good.entry_view(), 1).status(), Status::CorruptData());
}

TEST(ArcTable, ATableMayStepOverAPieceTooShortToHold) {
  // Piece 1 is skipped: piece 0 ends at u = 1 and piece 2 starts at u = 0.
  const Table t = Build({{0, 0, int32_t{1} << 29, 2, [](double s) { return 2 * s; }, [](double) { return 2.0; }},
                         {2, int32_t{1} << 29, int32_t{1} << 30, 2, [](double s) { return 2 * s - 1; },
                          [](double) { return 2.0; }}});
  const Result<ArcTable> table = ArcTable::Create(t.span_view(), t.entry_view(), 3);
  ASSERT_TRUE(table.ok());
  EXPECT_EQ(table->ArcLengthAt(1, UnitQ2_30::FromRaw(5)).status(), Status::OutOfRange());
}

}  // namespace
}  // namespace glidepath
