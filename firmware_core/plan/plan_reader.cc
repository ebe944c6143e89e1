// PlanReader: the checks of Open(), the per-move decoder, and random access to segment runs.
#include "glidepath/plan/plan_reader.h"

#include "glidepath/base/byte_reader.h"
#include "glidepath/plan/crc32.h"
#include "plan_reader_fail.h"
#include "glidepath/segment/axis_cubic.h"

namespace glidepath {

namespace {

static_assert(kPlanCurveRecordBytes == kCurveRecordBytes && kPlanSpanRecordBytes == kArcSpanRecordBytes &&
                  kPlanEntryRecordBytes == kArcEntryRecordBytes,
              "the plan's record sizes are the curve's and the table's");

Status ReadRunAt(Span<const uint8_t> blob, size_t offset, PlanRun* out) {
  ByteReader r(blob);
  GLIDEPATH_TRY(r.Seek(offset));
  PlanRun run;
  GLIDEPATH_TRY(r.ReadU32(&run.segment_ticks));
  GLIDEPATH_TRY(r.ReadU32(&run.count));
  if (run.segment_ticks < 1 || run.segment_ticks > kMaxSegmentTicks || run.count < 1) return Status::CorruptData();
  *out = run;
  return Status::Ok();
}

}  // namespace

Status Fail(PlanError* error, Status status, PlanField field, uint32_t move, uint32_t index, size_t offset) {
  if (error != nullptr) {
    error->status = status;
    error->field = field;
    error->move = move;
    error->index = index;
    error->byte_offset = static_cast<uint32_t>(offset);
  }
  return status;
}

const char* PlanFieldName(PlanField field) {
  switch (field) {
    case PlanField::kNone: return "none";
    case PlanField::kSize: return "size";
    case PlanField::kMagic: return "magic";
    case PlanField::kVersion: return "version";
    case PlanField::kHeader: return "header";
    case PlanField::kChecksum: return "checksum";
    case PlanField::kCapacity: return "capacity";
    case PlanField::kAxis: return "axis";
    case PlanField::kMoveRecord: return "record";
    case PlanField::kCurve: return "curve";
    case PlanField::kTable: return "table";
    case PlanField::kProfile: return "profile";
    case PlanField::kRuns: return "runs";
    case PlanField::kJoin: return "join";
    case PlanField::kTotals: return "totals";
    case PlanField::kSegments: return "segments";
  }
  return "unknown";
}

Status PlanReader::Open(Span<const uint8_t> blob, MoveStorage& scratch, PlanError* error) {
  open_ = false;
  blob_ = Span<const uint8_t>();
  const Status corrupt = Status::CorruptData();
  if (blob.size() < kPlanHeaderBytes + kPlanChecksumBytes) return Fail(error, corrupt, PlanField::kSize, 0, 0, 0);
  ByteReader r(blob);
  for (uint8_t expected : kPlanMagic) {
    uint8_t byte = 0;
    GLIDEPATH_TRY(r.ReadU8(&byte));
    if (byte != expected) return Fail(error, corrupt, PlanField::kMagic, 0, 0, 0);
  }
  uint16_t version = 0, header_bytes = 0, reserved16 = 0;
  GLIDEPATH_TRY(r.ReadU16(&version));
  if (version != kPlanVersion) return Fail(error, corrupt, PlanField::kVersion, 0, 0, 4);
  GLIDEPATH_TRY(r.ReadU16(&header_bytes));
  PlanHeader h;
  GLIDEPATH_TRY(r.ReadU32(&h.total_bytes));
  if (header_bytes != kPlanHeaderBytes) return Fail(error, corrupt, PlanField::kHeader, 0, 0, 6);
  if (h.total_bytes != blob.size()) return Fail(error, corrupt, PlanField::kSize, 0, 0, 8);

  // The checksum covers everything before it; check it before trusting any count.
  const size_t crc_offset = blob.size() - kPlanChecksumBytes;
  ByteReader crc_reader(blob);
  uint32_t stored_crc = 0;
  GLIDEPATH_TRY(crc_reader.Seek(crc_offset));
  GLIDEPATH_TRY(crc_reader.ReadU32(&stored_crc));
  if (Crc32::Of(blob.first(crc_offset)) != stored_crc) {
    return Fail(error, corrupt, PlanField::kChecksum, 0, 0, crc_offset);
  }

  // Each field checked as it is read, so that an error names its own byte.
  uint8_t axis_count = 0, reserved8 = 0;
  uint32_t reserved32 = 0;
  const auto header_error = [&](size_t at) { return Fail(error, corrupt, PlanField::kHeader, 0, 0, at); };
  GLIDEPATH_TRY(r.ReadU32(&h.tick_hz));
  if (h.tick_hz < 1 || h.tick_hz > kMaxPlanTickHz) return header_error(12);
  GLIDEPATH_TRY(r.ReadU32(&h.move_count));
  if (h.move_count == 0) return header_error(16);
  GLIDEPATH_TRY(r.ReadU8(&axis_count));
  if (axis_count < 1 || axis_count > kMaxPlanAxes) return header_error(20);
  GLIDEPATH_TRY(r.ReadU8(&reserved8));
  if (reserved8 != 0) return header_error(21);
  GLIDEPATH_TRY(r.ReadU16(&reserved16));
  if (reserved16 != 0) return header_error(22);
  GLIDEPATH_TRY(r.ReadU64(&h.total_ticks));
  if (h.total_ticks < 2 || h.total_ticks > kMaxPlanTicks + 1) return header_error(24);
  GLIDEPATH_TRY(r.ReadU32(&h.max_pieces));
  GLIDEPATH_TRY(r.ReadU32(&h.max_spans));
  GLIDEPATH_TRY(r.ReadU32(&h.max_entries));
  GLIDEPATH_TRY(r.ReadU32(&reserved32));
  if (reserved32 != 0) return header_error(44);
  h.axis_count = axis_count;

  for (uint32_t i = 0; i < axis_count; ++i) {
    const size_t at = r.position();
    PlanAxis axis;
    int64_t v_max = 0, a_max = 0;
    GLIDEPATH_TRY(r.ReadI32(&axis.min_counts));
    GLIDEPATH_TRY(r.ReadI32(&axis.max_counts));
    GLIDEPATH_TRY(r.ReadI64(&v_max));
    GLIDEPATH_TRY(r.ReadI64(&a_max));
    if (axis.min_counts > axis.max_counts || v_max < 0 || a_max < 0) {
      return Fail(error, corrupt, PlanField::kAxis, 0, i, at);
    }
    axis.v_max = VelocityQ32_32::FromRaw(v_max);
    axis.a_max = AccelQ32_32::FromRaw(a_max);
    axes_[i] = axis;
  }

  // Every move, decoded and checked; the totals follow from them.
  header_ = h;
  blob_ = blob;
  size_t offset = r.position();
  first_move_offset_ = offset;
  uint64_t ticks = 1;
  uint32_t max_pieces = 0, max_spans = 0, max_entries = 0;
  PositionQ32_32 previous_end[kMaxPlanAxes];
  for (uint32_t m = 0; m < h.move_count; ++m) {
    size_t record_bytes = 0;
    const Status decoded = DecodeMove(offset, m, scratch, &record_bytes, error);
    if (!decoded.ok()) {
      blob_ = Span<const uint8_t>();
      return decoded;
    }
    for (uint32_t a = 0; a < axis_count && m > 0; ++a) {
      if (scratch.start(a) != previous_end[a]) {
        blob_ = Span<const uint8_t>();
        return Fail(error, corrupt, PlanField::kJoin, m, a, offset);
      }
    }
    for (uint32_t a = 0; a < axis_count; ++a) previous_end[a] = scratch.end(a);
    ticks += static_cast<uint64_t>(scratch.ticks()) + scratch.dwell_ticks();
    const uint32_t pieces = scratch.curve().piece_count();
    const uint32_t spans = scratch.table().span_count();
    const uint32_t entries = scratch.table().entry_count();
    if (pieces > max_pieces) max_pieces = pieces;
    if (spans > max_spans) max_spans = spans;
    if (entries > max_entries) max_entries = entries;
    offset += record_bytes;
  }
  // The header field that the moves contradict, by its byte.
  const size_t bad_total = offset != crc_offset          ? offset
                           : ticks != h.total_ticks       ? 24
                           : max_pieces != h.max_pieces   ? 32
                           : max_spans != h.max_spans     ? 36
                           : max_entries != h.max_entries ? 40
                                                          : 0;
  if (bad_total != 0) {
    blob_ = Span<const uint8_t>();
    return Fail(error, corrupt, PlanField::kTotals, 0, 0, bad_total);
  }
  open_ = true;
  Rewind();
  return Status::Ok();
}

void PlanReader::Rewind() {
  next_offset_ = first_move_offset_;
  next_move_ = 0;
}

Status PlanReader::NextMove(MoveStorage& out, PlanError* error) {
  if (!open_) return Status::InvalidArgument();
  if (next_move_ >= header_.move_count) return Status::Empty();
  size_t record_bytes = 0;
  GLIDEPATH_TRY(DecodeMove(next_offset_, next_move_, out, &record_bytes, error));
  next_offset_ += record_bytes;
  ++next_move_;
  return Status::Ok();
}

Status PlanReader::ReadRun(const MoveStorage& move, uint32_t run, PlanRun* out) const {
  if (run >= move.run_count()) return Status::OutOfRange();
  return ReadRunAt(blob_, move.runs_offset_ + static_cast<size_t>(run) * kPlanRunBytes, out);
}

Status PlanReader::CheckRuns(size_t runs_at, uint32_t count, uint32_t ticks, uint32_t index, uint64_t* segments,
                             PlanError* error) const {
  const Status corrupt = Status::CorruptData();
  uint64_t run_ticks = 0, run_segments = 0;
  for (uint32_t i = 0; i < count; ++i) {
    PlanRun run;
    if (!ReadRunAt(blob_, runs_at + static_cast<size_t>(i) * kPlanRunBytes, &run).ok()) {
      return Fail(error, corrupt, PlanField::kRuns, index, i, runs_at);
    }
    run_ticks += uint64_t{run.segment_ticks} * run.count;
    run_segments += run.count;
    if (run_ticks > ticks) return Fail(error, corrupt, PlanField::kRuns, index, i, runs_at);
  }
  if (run_ticks != ticks) return Fail(error, corrupt, PlanField::kRuns, index, count, runs_at);
  *segments = run_segments;
  return Status::Ok();
}

Status PlanReader::DecodeMove(size_t offset, uint32_t index, MoveStorage& out, size_t* record_bytes,
                              PlanError* error) const {
  const Status corrupt = Status::CorruptData();
  ByteReader r(blob_);
  if (!r.Seek(offset).ok()) return Fail(error, corrupt, PlanField::kMoveRecord, index, 0, offset);
  MoveFrame f;
  const bool framed = r.ReadU32(&f.bytes).ok() && r.ReadU32(&f.ticks).ok() && r.ReadU32(&f.dwell).ok() &&
                      r.ReadU32(&f.trigger).ok() && r.ReadU32(&f.pieces).ok() && r.ReadU32(&f.spans).ok() &&
                      r.ReadU32(&f.entries).ok() && r.ReadU32(&f.runs).ok() && r.ReadU8(&f.profile_type).ok() &&
                      r.ReadU8(&f.kind).ok() && r.ReadU16(&f.profile_pieces).ok() && r.ReadU32(&f.reserved).ok();
  if (!framed) return Fail(error, corrupt, PlanField::kMoveRecord, index, 0, offset);
  if (f.kind == kPlanMoveKindSegments) return DecodeSegmentsMove(offset, index, f, out, record_bytes, error);
  const uint32_t bytes = f.bytes, ticks = f.ticks, dwell = f.dwell, trigger = f.trigger, pieces = f.pieces,
                 spans = f.spans, entries = f.entries, runs = f.runs, reserved32 = f.reserved;
  const uint8_t profile_type = f.profile_type, reserved8 = f.kind;
  const uint16_t profile_pieces = f.profile_pieces;
  const uint32_t axes = header_.axis_count;
  // The size the counts imply, in 64 bits so that no count can wrap it.
  const uint64_t implied = kPlanMoveHeaderBytes + uint64_t{pieces} * axes * kPlanCurveRecordBytes +
                           uint64_t{spans} * kPlanSpanRecordBytes + uint64_t{entries} * kPlanEntryRecordBytes +
                           uint64_t{profile_pieces} * kPlanProfilePieceBytes + uint64_t{runs} * kPlanRunBytes;
  if (implied != bytes || bytes > blob_.size() - offset) return Fail(error, corrupt, PlanField::kMoveRecord, index, 0, offset);
  // The field that is wrong, by its byte in the record.
  const uint32_t bad_field = ticks < 1 || ticks > kMaxPlanTicks ? 4
                             : dwell > kMaxPlanTicks            ? 8
                             : trigger > dwell                  ? 12
                             : pieces < 1                       ? 16
                             : spans < 1                        ? 20
                             : runs < 1                         ? 28
                             : reserved8 != 0                   ? 33
                             : profile_pieces < 1               ? 34
                             : reserved32 != 0                  ? 36
                                                                : 0;
  if (bad_field != 0) return Fail(error, corrupt, PlanField::kMoveRecord, index, 0, offset + bad_field);

  // Curve and table records stay in the blob: views over them, checked where they lie, then the
  // joins between the curve's pieces.
  const size_t curve_at = r.position();
  const size_t curve_bytes = size_t{pieces} * axes * kPlanCurveRecordBytes;
  if (!r.Skip(curve_bytes).ok()) return Fail(error, corrupt, PlanField::kCurve, index, 0, curve_at);
  const Result<Curve> curve = Curve::OverRecords(CurveDesc{pieces, axes}, blob_.subspan(curve_at, curve_bytes));
  if (!curve.ok()) return Fail(error, corrupt, PlanField::kCurve, index, 0, curve_at);
  for (uint32_t p = 0; p + 1 < pieces; ++p) {
    for (uint32_t a = 0; a < axes; ++a) {
      const PositionQ32_32 end = EvaluatePosition(curve->coeffs(p, a), UnitQ2_30::FromRaw(kUnitOneRaw));
      const PositionQ32_32 start = EvaluatePosition(curve->coeffs(p + 1, a), UnitQ2_30::FromRaw(0));
      if (end != start) return Fail(error, corrupt, PlanField::kCurve, index, p + 1, curve_at);
    }
  }

  const size_t table_at = r.position();
  const size_t span_bytes = size_t{spans} * kPlanSpanRecordBytes;
  const size_t entry_bytes = size_t{entries} * kPlanEntryRecordBytes;
  if (!r.Skip(span_bytes + entry_bytes).ok()) return Fail(error, corrupt, PlanField::kTable, index, 0, table_at);
  const Result<ArcTable> table = ArcTable::OverRecords(blob_.subspan(table_at, span_bytes),
                                                       blob_.subspan(table_at + span_bytes, entry_bytes), pieces);
  if (!table.ok()) return Fail(error, corrupt, PlanField::kTable, index, 0, table_at);

  // The profile stays in the blob: a view over its records, checked where they lie.
  const size_t profile_at = r.position();
  const size_t profile_bytes = size_t{profile_pieces} * kPlanProfilePieceBytes;
  if (!r.Skip(profile_bytes).ok()) return Fail(error, corrupt, PlanField::kProfile, index, 0, profile_at);
  const ProfileView profile = ProfileView::OverRecords(static_cast<ProfileType>(profile_type),
                                                       blob_.subspan(profile_at, profile_bytes));
  if (!ValidateProfile(profile).ok()) return Fail(error, corrupt, PlanField::kProfile, index, 0, profile_at);

  // Runs stay in the blob; here they are only checked to add up to the move's ticks.
  const size_t runs_at = r.position();
  uint64_t segments = 0;
  GLIDEPATH_TRY(CheckRuns(runs_at, runs, ticks, index, &segments, error));

  out.index_ = index;
  out.ticks_ = ticks;
  out.dwell_ticks_ = dwell;
  out.trigger_ticks_ = trigger;
  out.run_count_ = runs;
  out.runs_offset_ = runs_at;
  out.kind_ = PlanMoveKind::kCurve;
  out.segment_count_ = 0;
  out.knots_offset_ = 0;
  out.curve_ = *curve;
  out.profile_ = profile;
  out.table_ = *table;
  for (uint32_t a = 0; a < axes; ++a) {
    out.start_[a] = EvaluatePosition(curve->coeffs(0, a), UnitQ2_30::FromRaw(0));
    out.end_[a] = EvaluatePosition(curve->coeffs(pieces - 1, a), UnitQ2_30::FromRaw(kUnitOneRaw));
  }
  *record_bytes = bytes;
  return Status::Ok();
}

}  // namespace glidepath
