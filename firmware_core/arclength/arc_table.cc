// ArcTable: index arithmetic for the interval, cubic Hermite in Q.54 for u, bisection for s(u).
#include "glidepath/arclength/arc_table.h"

#include "glidepath/base/wide.h"

namespace glidepath {

namespace {

constexpr int kExtraBits = kArcHermiteFracBits - UnitQ2_30::kFracBits;  // 24
constexpr uint64_t kOneQ32 = uint64_t{1} << 32;

// The interval's cubic in t in [0, 1] (t as Q0.32): u(t) = u0 + ((c3 t + c2) t + c1) t, all Q.54.
struct HermiteCubic {
  int64_t u0 = 0;
  int64_t u1 = 0;
  int64_t c1 = 0;
  int64_t c2 = 0;
  int64_t c3 = 0;
};

HermiteCubic MakeHermite(const ArcTableEntry& e0, const ArcTableEntry& e1,
                         uint64_t interval_width) {
  HermiteCubic h;
  h.u0 = static_cast<int64_t>(e0.u) * (int64_t{1} << kExtraBits);
  h.u1 = static_cast<int64_t>(e1.u) * (int64_t{1} << kExtraBits);
  const int64_t rise = h.u1 - h.u0;
  const int64_t t0 = ArcIntervalTangent(e0.du_ds, interval_width);
  const int64_t t1 = ArcIntervalTangent(e1.du_ds, interval_width);
  h.c1 = t0;
  h.c2 = 3 * rise - 2 * t0 - t1;
  h.c3 = t0 + t1 - 2 * rise;
  return h;
}

// (p * t) / 2^32 rounded; |p| < 2^60 and t <= 2^32, so the result fits.
int64_t MulT(int64_t p, uint64_t t) {
  return ShiftRightRound(MulS64(p, static_cast<int64_t>(t)), 32).ToInt64Unchecked();
}

// u(t), kept between the interval's end values (rounding may step one unit past them).
int64_t HermiteValue(const HermiteCubic& h, uint64_t t) {
  const int64_t u = h.u0 + MulT(MulT(MulT(h.c3, t) + h.c2, t) + h.c1, t);
  if (u < h.u0) return h.u0;
  if (u > h.u1) return h.u1;
  return u;
}

// du/dt in u per interval (Q.54), at least 0.
int64_t HermiteSlope(const HermiteCubic& h, uint64_t t) {
  const int64_t slope = MulT(MulT(3 * h.c3, t) + 2 * h.c2, t) + h.c1;
  return slope < 0 ? 0 : slope;
}

int32_t ToUnitRaw(int64_t u54) { return static_cast<int32_t>(RoundShift(u54, kExtraBits)); }

uint32_t LastEntry(const ArcTableSpanDesc& span) { return span.first_entry + span.interval_count; }

}  // namespace

int64_t ArcIntervalTangent(int64_t du_ds, uint64_t interval_width) {
  // Q32.32 * Q0.62 = Q.94; to Q.54 drops 40 bits. Saturates, so that a corrupt slope fails the
  // monotonicity check instead of wrapping.
  constexpr int kShift = RateQ32_32::kFracBits + 62 - kArcHermiteFracBits;
  GLIDEPATH_ASSERT(interval_width <= (uint64_t{1} << 62));
  const Int128 t = ShiftRightRound(MulS64(du_ds, static_cast<int64_t>(interval_width)), kShift);
  if (!t.FitsInt64()) return t.is_negative() ? INT64_MIN : INT64_MAX;
  return t.ToInt64Unchecked();
}

namespace {

// The interval k of a span holding s_raw (in [s_begin, s_end]) and where in it, t in Q0.32.
void IntervalOf(const ArcTableSpanDesc& span, int32_t s_raw, uint32_t* k_out, uint64_t* t_out) {
  GLIDEPATH_ASSERT(s_raw >= span.s_begin && s_raw <= span.s_end);
  const uint32_t n = span.interval_count;
  uint32_t k = n - 1;
  uint64_t t = kOneQ32;
  if (s_raw != span.s_end) {
    const uint64_t offset = static_cast<uint64_t>(s_raw - span.s_begin);
    const Int128 position =
        ShiftRightFloor(MulU64(offset, span.index_scale), 31);  // intervals, Q.32
    const uint64_t q32 = position.lo;
    if ((q32 >> 32) < n) {
      k = static_cast<uint32_t>(q32 >> 32);
      t = q32 & (kOneQ32 - 1);
    }
  }
  *k_out = k;
  *t_out = t;
}

// The point at t of the interval between entries e0 and e1 of the span.
Result<ArcPoint> PointInInterval(const ArcTableSpanDesc& span, const ArcTableEntry& e0,
                                 const ArcTableEntry& e1, uint64_t t) {
  const HermiteCubic h = MakeHermite(e0, e1, span.interval_width);
  ArcPoint point;
  point.piece = span.piece;
  point.u = UnitQ2_30::FromRaw(ToUnitRaw(HermiteValue(h, t)));
  // du/ds = du/dt * N / W, and N / W in normalized s is index_scale / 2^33.
  const Int128 du_ds =
      ShiftRightRound(MulU64(static_cast<uint64_t>(HermiteSlope(h, t)), span.index_scale),
                      kArcHermiteFracBits + 33 - RateQ32_32::kFracBits);
  if (!du_ds.FitsInt64()) return Status::Overflow();
  point.du_ds = RateQ32_32::FromRaw(du_ds.ToInt64Unchecked());
  return point;
}

// The spans and entries of a table as ValidateTable reads them, from decoded arrays.
struct DecodedTable {
  Span<const ArcTableSpanDesc> spans;
  Span<const ArcTableEntry> entries;
  uint32_t span_count() const { return static_cast<uint32_t>(spans.size()); }
  uint64_t entry_count() const { return entries.size(); }
  const ArcTableSpanDesc& span(uint32_t i) const { return spans[i]; }
  const ArcTableEntry& entry(uint64_t i) const { return entries[static_cast<size_t>(i)]; }
};

}  // namespace

Result<ArcPoint> InterpolateArcSpan(const ArcTableSpanDesc& span, Span<const ArcTableEntry> entries,
                                    int32_t s_raw) {
  GLIDEPATH_ASSERT(entries.size() == static_cast<size_t>(span.interval_count) + 1);
  uint32_t k = 0;
  uint64_t t = 0;
  IntervalOf(span, s_raw, &k, &t);
  return PointInInterval(span, entries[k], entries[k + 1], t);
}

namespace {

// ValidateArcTable over any table that gives span_count(), span(i), entry_count(), entry(i).
template <typename Table>
Status ValidateTable(const Table& table, uint32_t piece_count) {
  const uint32_t span_count = table.span_count();
  const uint64_t entry_count = table.entry_count();
  if (span_count == 0) return Status::CorruptData();
  uint64_t expected_entries = 0;
  // Of the previous span: its end, its piece and the u of its last entry.
  int32_t s_end_before = 0;
  uint32_t piece_before = 0;
  int32_t last_u_before = 0;
  for (uint32_t i = 0; i < span_count; ++i) {
    const ArcTableSpanDesc span = table.span(i);
    GLIDEPATH_TRY(span.Validate());
    if (span.first_entry != expected_entries) return Status::CorruptData();
    expected_entries += static_cast<uint64_t>(span.interval_count) + 1;
    if (expected_entries > entry_count) return Status::CorruptData();
    if (span.piece >= piece_count) return Status::CorruptData();
    if (span.s_begin != s_end_before) return Status::CorruptData();  // the first: at 0
    // expected_entries <= entry_count above: every index below is in range. Each entry is read
    // once, checked, and compared with the one before it in the span.
    ArcTableEntry e0{};
    int32_t first_u = 0;
    for (uint32_t e = span.first_entry; e <= LastEntry(span); ++e) {
      const ArcTableEntry e1 = table.entry(e);
      GLIDEPATH_TRY(e1.Validate());
      if (e == span.first_entry) {
        first_u = e1.u;
      } else {
        if (e1.u < e0.u) return Status::CorruptData();
        const int64_t bound = 3 * static_cast<int64_t>(e1.u - e0.u) * (int64_t{1} << kExtraBits);
        if (ArcIntervalTangent(e0.du_ds, span.interval_width) > bound ||
            ArcIntervalTangent(e1.du_ds, span.interval_width) > bound) {
          return Status::CorruptData();
        }
      }
      e0 = e1;
    }
    if (i > 0) {
      if (span.piece == piece_before) {
        if (first_u != last_u_before) return Status::CorruptData();
      } else if (span.piece < piece_before || last_u_before != kUnitOneRaw || first_u != 0) {
        return Status::CorruptData();
      }
    } else if (first_u != 0) {
      return Status::CorruptData();
    }
    s_end_before = span.s_end;
    piece_before = span.piece;
    last_u_before = e0.u;
  }
  if (expected_entries != entry_count) return Status::CorruptData();
  if (s_end_before != kUnitOneRaw || last_u_before != kUnitOneRaw) return Status::CorruptData();
  return Status::Ok();
}

}  // namespace

Status ValidateArcTable(Span<const ArcTableSpanDesc> spans, Span<const ArcTableEntry> entries,
                        uint32_t piece_count) {
  return ValidateTable(DecodedTable{spans, entries}, piece_count);
}

Result<ArcTable> ArcTable::Create(Span<const ArcTableSpanDesc> spans,
                                  Span<const ArcTableEntry> entries, uint32_t piece_count) {
  GLIDEPATH_TRY(ValidateArcTable(spans, entries, piece_count));
  if (spans.size() > UINT32_MAX || entries.size() > UINT32_MAX) return Status::CorruptData();
  ArcTable table;
  table.spans_ = spans;
  table.entries_ = entries;
  table.span_count_ = static_cast<uint32_t>(spans.size());
  table.entry_count_ = static_cast<uint32_t>(entries.size());
  return table;
}

Status ArcTable::OverRecords(const uint8_t* span_records, uint32_t span_count,
                             const uint8_t* entry_records, uint32_t entry_count,
                             uint32_t piece_count, ArcTable* out) {
  ArcTable table;
  table.span_records_ = span_records;
  table.entry_records_ = entry_records;
  table.span_count_ = span_count;
  table.entry_count_ = entry_count;
  GLIDEPATH_TRY(ValidateTable(table, piece_count));
  *out = table;
  return Status::Ok();
}

namespace {

// Whether span i exists and holds s_raw; *out gets it when it exists.
bool SpanHolds(const ArcTable& table, uint32_t i, int32_t s_raw, ArcTableSpanDesc* out) {
  if (i >= table.span_count()) return false;
  *out = table.span(i);
  return out->s_begin <= s_raw && s_raw <= out->s_end;
}

}  // namespace

uint32_t ArcTable::FindSpan(int32_t s_raw) const {
  // The first span whose end is at or after s: spans are contiguous and ascending.
  uint32_t lo = 0, hi = span_count_ - 1;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (span(mid).s_end < s_raw) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

Result<ArcPoint> ArcTable::Lookup(UnitQ2_30 s) const {
  uint32_t hint = 0;
  return Lookup(s, &hint);
}

Result<ArcPoint> ArcTable::Lookup(UnitQ2_30 s, uint32_t* span_hint) const {
  GLIDEPATH_ASSERT(span_count_ > 0 && span_hint != nullptr);
  const int32_t x = s.raw();
  if (x < 0 || x > kUnitOneRaw) return Status::InvalidArgument();
  // The hinted span, else the next one, else a binary search: each span decoded once.
  uint32_t i = *span_hint;
  ArcTableSpanDesc found{};
  if (!SpanHolds(*this, i, x, &found) && !SpanHolds(*this, ++i, x, &found)) {
    i = FindSpan(x);
    found = span(i);
  }
  *span_hint = i;
  uint32_t k = 0;
  uint64_t t = 0;
  IntervalOf(found, x, &k, &t);
  return PointInInterval(found, entry(found.first_entry + k), entry(found.first_entry + k + 1), t);
}

Result<UnitQ2_30> ArcTable::ArcLengthAt(uint32_t piece, UnitQ2_30 u) const {
  GLIDEPATH_ASSERT(span_count_ > 0);
  const int32_t x = u.raw();
  if (x < 0 || x > kUnitOneRaw) return Status::InvalidArgument();
  // The first span past (piece, u) in the order of (piece, last u).
  uint32_t lo = 0, hi = span_count_;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    const ArcTableSpanDesc candidate = span(mid);
    const bool before =
        candidate.piece < piece || (candidate.piece == piece && entry(LastEntry(candidate)).u < x);
    if (before) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (lo == span_count_ || span(lo).piece != piece) return Status::OutOfRange();
  const ArcTableSpanDesc found = span(lo);
  const uint32_t first = found.first_entry;
  if (entry(first).u > x) return Status::OutOfRange();  // only a skipped piece can leave such a gap
  // The interval a with entry a's u <= u <= entry a + 1's (counted from the span's first).
  uint32_t a = 0, b = found.interval_count;
  while (b - a > 1) {
    const uint32_t mid = a + (b - a) / 2;
    if (entry(first + mid).u <= x) {
      a = mid;
    } else {
      b = mid;
    }
  }
  const HermiteCubic h = MakeHermite(entry(first + a), entry(first + a + 1), found.interval_width);
  const int64_t target = static_cast<int64_t>(x) * (int64_t{1} << kExtraBits);
  // The largest t with u(t) <= target; u(t) is monotone (the Fritsch-Carlson bound).
  uint64_t t_lo = 0, t_hi = kOneQ32;
  if (HermiteValue(h, t_hi) <= target) {
    t_lo = t_hi;
  } else {
    while (t_hi - t_lo > 1) {
      const uint64_t mid = t_lo + (t_hi - t_lo) / 2;
      if (HermiteValue(h, mid) <= target) {
        t_lo = mid;
      } else {
        t_hi = mid;
      }
    }
  }
  // s = s_begin + (k + t) * width, width in Q0.62: Q.32 * Q.62 >> 64 gives Q2.30.
  const uint64_t intervals_q32 = (static_cast<uint64_t>(a) << 32) + t_lo;
  const Int128 offset = ShiftRightRound(MulU64(intervals_q32, found.interval_width), 64);
  int64_t s = found.s_begin + offset.ToInt64Unchecked();
  if (s > found.s_end) s = found.s_end;
  return UnitQ2_30::FromRaw(static_cast<int32_t>(s));
}

}  // namespace glidepath
