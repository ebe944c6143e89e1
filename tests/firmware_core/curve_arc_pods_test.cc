// The curve and arc-table plan records: Validate accepts what the host writes, rejects corruption.
#include <gtest/gtest.h>

#include <stdint.h>

#include "glidepath/arclength/arc_table_pods.h"
#include "glidepath/curve/curve_pods.h"

namespace glidepath {
namespace {

constexpr int64_t kCount = int64_t{1} << 24;  // one count in Q40.24

TEST(CurvePods, AcceptsBezierSizedCoefficients) {
  // Control points -p, p, -p, p with p = 2^30 counts: a = 8p, b = -12p, c = 6p, d = -p.
  const int64_t p = (int64_t{1} << 30) * kCount;
  const CurveCoeffs piece{8 * p, -12 * p, 6 * p, -p};
  EXPECT_EQ(piece.Validate(), Status::Ok());
  EXPECT_EQ((CurveDesc{3, 2}).Validate(), Status::Ok());
}

TEST(CurvePods, RejectsCoefficientsBeyondTheirBound) {
  EXPECT_EQ((CurveCoeffs{CurveCoeffs::kMaxMagnitudeRaw + 1, 0, 0, 0}).Validate(), Status::CorruptData());
  EXPECT_EQ((CurveCoeffs{0, 0, 0, -CurveCoeffs::kMaxMagnitudeRaw - 1}).Validate(), Status::CorruptData());
}

TEST(CurvePods, RejectsAHullOutsideTheCountRange) {
  const int64_t max_count = ((int64_t{1} << 31) - 1) * kCount;
  EXPECT_EQ((CurveCoeffs{0, 0, 0, max_count}).Validate(), Status::Ok());
  EXPECT_EQ((CurveCoeffs{0, 0, 0, max_count + 1}).Validate(), Status::CorruptData());
  // Ends in range, but the second control point (d + c/3) is out: c = 3 * 2^31 counts.
  EXPECT_EQ((CurveCoeffs{0, -3 * (int64_t{1} << 31) * kCount, 3 * (int64_t{1} << 31) * kCount, 0}).Validate(),
            Status::CorruptData());
}

TEST(CurvePods, RejectsBadShapes) {
  EXPECT_EQ((CurveDesc{0, 2}).Validate(), Status::CorruptData());
  EXPECT_EQ((CurveDesc{1, 0}).Validate(), Status::CorruptData());
  EXPECT_EQ((CurveDesc{1, 9}).Validate(), Status::CorruptData());
  EXPECT_EQ((CurveDesc{kMaxCurvePieces + 1, 1}).Validate(), Status::CorruptData());
}

// A span with N intervals over [s_begin, s_end] and its derived fields computed exactly.
ArcTableSpanDesc MakeSpan(int32_t s_begin, int32_t s_end, uint32_t n) {
  const unsigned __int128 w = static_cast<unsigned __int128>(s_end > s_begin ? s_end - s_begin : 1);
  ArcTableSpanDesc span{};
  span.piece = 0;
  span.first_entry = 0;
  span.interval_count = n;
  span.s_begin = s_begin;
  span.s_end = s_end;
  span.index_scale = static_cast<uint64_t>(((static_cast<unsigned __int128>(n) << 63) + w / 2) / w);
  span.interval_width = n == 0 ? 0 : static_cast<uint64_t>(((w << 32) + n / 2) / n);
  return span;
}

TEST(ArcTablePods, EntryRanges) {
  EXPECT_EQ((ArcTableEntry{0, 0, 0}).Validate(), Status::Ok());
  EXPECT_EQ((ArcTableEntry{kUnitOneRaw, 0, ArcTableEntry::kMaxDuDsRaw}).Validate(), Status::Ok());
  EXPECT_EQ((ArcTableEntry{kUnitOneRaw + 1, 0, 0}).Validate(), Status::CorruptData());
  EXPECT_EQ((ArcTableEntry{-1, 0, 0}).Validate(), Status::CorruptData());
  EXPECT_EQ((ArcTableEntry{5, 0, -1}).Validate(), Status::CorruptData());
  EXPECT_EQ((ArcTableEntry{5, 0, ArcTableEntry::kMaxDuDsRaw + 1}).Validate(), Status::CorruptData());
  EXPECT_EQ((ArcTableEntry{5, 1, 0}).Validate(), Status::CorruptData());
}

TEST(ArcTablePods, SpanConsistency) {
  EXPECT_EQ(MakeSpan(0, kUnitOneRaw, 7).Validate(), Status::Ok());
  EXPECT_EQ(MakeSpan(12345, 12345 + 3, 3).Validate(), Status::Ok());
  EXPECT_EQ(MakeSpan(5, 5 + 2, 3).Validate(), Status::CorruptData());  // more intervals than raw steps
  EXPECT_EQ(MakeSpan(0, kUnitOneRaw, 0).Validate(), Status::CorruptData());
  ArcTableSpanDesc span = MakeSpan(100, 1000, 4);
  span.s_end = 100;
  EXPECT_EQ(span.Validate(), Status::CorruptData());
  span = MakeSpan(0, kUnitOneRaw, 4);
  span.s_end = kUnitOneRaw + 1;
  EXPECT_EQ(span.Validate(), Status::CorruptData());
  span = MakeSpan(-1, 1000, 4);
  EXPECT_EQ(span.Validate(), Status::CorruptData());
  span = MakeSpan(0, 1000, 4);
  span.index_scale += 1u << 20;
  EXPECT_EQ(span.Validate(), Status::CorruptData());
  span = MakeSpan(0, 1000, 4);
  span.interval_width -= 3;
  EXPECT_EQ(span.Validate(), Status::CorruptData());
  span = MakeSpan(0, 1000, 4);
  span.reserved = 2;
  EXPECT_EQ(span.Validate(), Status::CorruptData());
  span = MakeSpan(0, 1000, 4);
  span.first_entry = UINT32_MAX - 2;
  EXPECT_EQ(span.Validate(), Status::CorruptData());
  span = MakeSpan(0, kUnitOneRaw, kMaxArcIntervalsPerSpan + 1);
  EXPECT_EQ(span.Validate(), Status::CorruptData());
}

}  // namespace
}  // namespace glidepath
