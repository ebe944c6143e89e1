// Plan records that the plan fuzzer found tripping an assertion behind validation, each now
// refused by validation as corrupt data (a firmware must never trap on a bad blob).
#include <gtest/gtest.h>

#include <cstdint>

#include "glidepath/arclength/arc_table.h"
#include "glidepath/arclength/arc_table_pods.h"

namespace glidepath {
namespace {

// One interval over the whole normalized range: interval_width is W * 2^32 = 2^62 exactly.
ArcTableSpanDesc WholeRangeSpan() {
  ArcTableSpanDesc span{};
  span.piece = 0;
  span.first_entry = 0;
  span.interval_count = 1;
  span.s_begin = 0;
  span.s_end = kUnitOneRaw;
  span.index_scale = uint64_t{1} << 33;
  span.interval_width = uint64_t{1} << 62;
  return span;
}

TEST(HostileRecords, IntervalWidthPast2To62IsCorruptNotAnAssertion) {
  ArcTableSpanDesc span = WholeRangeSpan();
  ASSERT_EQ(span.Validate(), Status::Ok());
  // Within the span check's rounding tolerance, but past what ArcIntervalTangent accepts.
  span.interval_width += 1;
  EXPECT_EQ(span.Validate(), Status::CorruptData());
  const ArcTableEntry entries[2] = {{0, 0, int64_t{1} << 32}, {kUnitOneRaw, 0, int64_t{1} << 32}};
  EXPECT_EQ(ValidateArcTable(Span<const ArcTableSpanDesc>(&span, 1), Span<const ArcTableEntry>(entries, 2), 1),
            Status::CorruptData());
  // The exact width still validates, table and all.
  const ArcTableSpanDesc good = WholeRangeSpan();
  EXPECT_EQ(ValidateArcTable(Span<const ArcTableSpanDesc>(&good, 1), Span<const ArcTableEntry>(entries, 2), 1),
            Status::Ok());
}

}  // namespace
}  // namespace glidepath
