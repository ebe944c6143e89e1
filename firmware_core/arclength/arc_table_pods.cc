// Validation of the arc-table records a plan carries, each on its own.
#include "glidepath/arclength/arc_table_pods.h"

#include "glidepath/base/wide.h"

namespace glidepath {

Status ArcTableEntry::Validate() const {
  if (u < 0 || u > kUnitOneRaw) return Status::CorruptData();
  if (du_ds < 0 || du_ds > kMaxDuDsRaw) return Status::CorruptData();
  if (reserved != 0) return Status::CorruptData();
  return Status::Ok();
}

namespace {

// |a - b| <= limit for 128-bit a, b (both below 2^127 in magnitude here), read off the
// difference's words: 0 to limit has a high word 0, -limit to -1 a high word -1 and a low word
// whose complement (|d| - 1) is below limit. Out of line: inlined twice, it was 0.2 KB more on
// the Cortex-M0+.
__attribute__((noinline)) bool WithinOf(const Int128& a, const Int128& b, uint64_t limit) {
  const Int128 d = Sub(a, b);
  return d.hi == 0 ? d.lo <= limit : d.hi == -1 && ~d.lo < limit;
}

}  // namespace

Status ArcTableSpanDesc::Validate() const {
  if (reserved != 0) return Status::CorruptData();
  if (s_begin < 0 || s_end > kUnitOneRaw || s_begin >= s_end) return Status::CorruptData();
  const uint32_t width = static_cast<uint32_t>(s_end - s_begin);
  if (interval_count < 1 || interval_count > kMaxArcIntervalsPerSpan || interval_count > width) {
    return Status::CorruptData();
  }
  if (first_entry > UINT32_MAX - interval_count) return Status::CorruptData();
  // index_scale * W must be N * 2^63 to within W / 2 (rounding); interval_width * N must be
  // W * 2^32 to within N / 2.
  const Int128 scaled = MulU64(index_scale, width);
  if (!WithinOf(scaled, ShiftLeft(Int128{0, interval_count}, 63), width))
    return Status::CorruptData();
  // The tolerance below lets one interval over the whole range reach 2^62 + 1, past what the
  // table's tangent arithmetic takes (ArcIntervalTangent asserts it): refuse it here, as data.
  if (interval_width > (uint64_t{1} << 62)) return Status::CorruptData();
  const Int128 widened = MulU64(interval_width, interval_count);
  if (!WithinOf(widened, ShiftLeft(Int128{0, width}, 32), interval_count))
    return Status::CorruptData();
  return Status::Ok();
}

}  // namespace glidepath
