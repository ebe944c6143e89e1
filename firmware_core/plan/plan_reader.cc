// PlanReader: the checks of Open(), the per-move decoder, and random access to segment runs.
#include "glidepath/plan/plan_reader.h"

#include "glidepath/base/byte_reader.h"
#include "glidepath/plan/crc32.h"
#include "glidepath/segment/axis_cubic.h"
#include "plan_reader_fail.h"

namespace glidepath {

namespace {

static_assert(kPlanCurveRecordBytes == kCurveRecordBytes &&
                  kPlanSpanRecordBytes == kArcSpanRecordBytes &&
                  kPlanEntryRecordBytes == kArcEntryRecordBytes,
              "the plan's record sizes are the curve's and the table's");

Status ReadRunAt(Span<const uint8_t> blob, size_t offset, PlanRun* out) {
  if (offset > blob.size() || blob.size() - offset < kPlanRunBytes) return Status::CorruptData();
  PlanRun run;
  run.segment_ticks = LoadU32LE(blob.data() + offset);
  run.count = LoadU32LE(blob.data() + offset + 4);
  if (run.segment_ticks < 1 || run.segment_ticks > kMaxSegmentTicks || run.count < 1)
    return Status::CorruptData();
  *out = run;
  return Status::Ok();
}

// Inlined into Open (as its own lines were) and into axis(), which a firmware links only if it
// calls it.
__attribute__((always_inline)) inline PlanAxis LoadAxisRecord(const uint8_t* p) {
  PlanAxis axis;
  axis.min_counts = LoadI32LE(p);
  axis.max_counts = LoadI32LE(p + 4);
  axis.v_max = VelocityQ32_32::FromRaw(LoadI64LE(p + 8));
  axis.a_max = AccelQ32_32::FromRaw(LoadI64LE(p + 16));
  return axis;
}

}  // namespace

Status Fail(PlanError* error, Status status, PlanField field, uint32_t move, uint32_t index,
            size_t offset) {
  if (error != nullptr) {
    error->status = status;
    error->field = field;
    error->move = move;
    error->index = index;
    error->byte_offset = static_cast<uint32_t>(offset);
  }
  return status;
}

Status Corrupt(PlanError* error, PlanField field, uint32_t move, size_t offset) {
  return Fail(error, Status::CorruptData(), field, move, 0, offset);
}

Status CorruptAt(PlanError* error, PlanField field, uint32_t move, uint32_t index, size_t offset) {
  return Fail(error, Status::CorruptData(), field, move, index, offset);
}

const char* PlanFieldName(PlanField field) {
  switch (field) {
    case PlanField::kNone:
      return "none";
    case PlanField::kSize:
      return "size";
    case PlanField::kMagic:
      return "magic";
    case PlanField::kVersion:
      return "version";
    case PlanField::kHeader:
      return "header";
    case PlanField::kChecksum:
      return "checksum";
    case PlanField::kCapacity:
      return "capacity";
    case PlanField::kAxis:
      return "axis";
    case PlanField::kMoveRecord:
      return "record";
    case PlanField::kCurve:
      return "curve";
    case PlanField::kTable:
      return "table";
    case PlanField::kProfile:
      return "profile";
    case PlanField::kRuns:
      return "runs";
    case PlanField::kJoin:
      return "join";
    case PlanField::kTotals:
      return "totals";
    case PlanField::kSegments:
      return "segments";
    case PlanField::kChunk:
      return "chunk";
  }
  return "unknown";
}

// The header helpers are inlined into Open (and OpenStream), so that the whole-blob path costs
// no more flash than when they were Open's own lines. Both take the plan's first bytes; the
// callers have checked that the fixed header lies inside them.
__attribute__((always_inline)) inline Status PlanReader::ReadHeaderStart(Span<const uint8_t> bytes,
                                                                         PlanHeader* h,
                                                                         PlanError* error) const {
  const uint8_t* const p = bytes.data();
  for (size_t i = 0; i < sizeof(kPlanMagic); ++i) {
    if (p[i] != kPlanMagic[i]) return Corrupt(error, PlanField::kMagic, 0, 0);
  }
  if (LoadU16LE(p + 4) != kPlanVersion) return Corrupt(error, PlanField::kVersion, 0, 4);
  h->total_bytes = LoadU32LE(p + 8);
  if (LoadU16LE(p + 6) != kPlanHeaderBytes) return Corrupt(error, PlanField::kHeader, 0, 6);
  return Status::Ok();
}

__attribute__((always_inline)) inline Status PlanReader::ReadHeaderFields(Span<const uint8_t> bytes,
                                                                          PlanHeader* out,
                                                                          PlanAxis* keep,
                                                                          PlanError* error) const {
  // The fixed header's fields are loaded where they lie, each checked in the order it lies, so
  // that an error names its own byte.
  const uint8_t* const p = bytes.data();
  PlanHeader& h = *out;
  h.tick_hz = LoadU32LE(p + 12);
  h.move_count = LoadU32LE(p + 16);
  const uint8_t axis_count = p[20];
  h.total_ticks = LoadU64LE(p + 24);
  h.max_pieces = LoadU32LE(p + 32);
  h.max_spans = LoadU32LE(p + 36);
  h.max_entries = LoadU32LE(p + 40);
  const size_t bad_header = h.tick_hz < 1 || h.tick_hz > kMaxPlanTickHz              ? 12
                            : h.move_count == 0                                      ? 16
                            : axis_count < 1 || axis_count > kMaxPlanAxes            ? 20
                            : p[21] != 0                                             ? 21
                            : LoadU16LE(p + 22) != 0                                 ? 22
                            : h.total_ticks < 2 || h.total_ticks > kMaxPlanTicks + 1 ? 24
                            : LoadU32LE(p + 44) != 0                                 ? 44
                                                                                     : 0;
  if (bad_header != 0) return Corrupt(error, PlanField::kHeader, 0, bad_header);
  h.axis_count = axis_count;

  ByteReader r(bytes);
  GLIDEPATH_TRY(r.Seek(kPlanHeaderBytes));
  for (uint32_t i = 0; i < axis_count; ++i) {
    const size_t at = r.position();
    GLIDEPATH_TRY(r.Skip(kPlanAxisBytes));
    const PlanAxis axis = LoadAxisRecord(p + at);
    if (axis.min_counts > axis.max_counts || axis.v_max.raw() < 0 || axis.a_max.raw() < 0) {
      return CorruptAt(error, PlanField::kAxis, 0, i, at);
    }
    if (keep != nullptr) keep[i] = axis;
  }
  return Status::Ok();
}

Status PlanReader::Open(Span<const uint8_t> blob, MoveStorage& scratch, PlanError* error) {
  open_ = false;
  blob_ = Span<const uint8_t>();
  source_ = nullptr;
  streamed_next_ = nullptr;
  if (blob.size() < kPlanHeaderBytes + kPlanChecksumBytes)
    return Corrupt(error, PlanField::kSize, 0, 0);
  // Read straight into header_ (a closed reader's header means nothing): no copy of it.
  PlanHeader& h = header_;
  GLIDEPATH_TRY(ReadHeaderStart(blob, &h, error));
  if (h.total_bytes != blob.size()) return Corrupt(error, PlanField::kSize, 0, 8);

  // The checksum covers everything before it; check it before trusting any count.
  const size_t crc_offset = blob.size() - kPlanChecksumBytes;
  if (Crc32::Of(blob.first(crc_offset)) != LoadU32LE(blob.data() + crc_offset)) {
    return Corrupt(error, PlanField::kChecksum, 0, crc_offset);
  }
  GLIDEPATH_TRY(ReadHeaderFields(blob, &h, nullptr, error));
  const uint32_t axis_count = h.axis_count;

  // Every move, decoded and checked; the totals follow from them.
  blob_ = blob;
  size_t offset = kPlanHeaderBytes + size_t{axis_count} * kPlanAxisBytes;
  first_move_offset_ = offset;
  uint64_t ticks = 1;
  uint32_t max_pieces = 0, max_spans = 0, max_entries = 0;
  int64_t previous_end[kMaxPlanAxes];  // raw, set for every axis before it is read (no zeroing)
  for (uint32_t m = 0; m < h.move_count; ++m) {
    size_t record_bytes = 0;
    const Status decoded = DecodeMove(offset, m, scratch, &record_bytes, error);
    if (!decoded.ok()) {
      blob_ = Span<const uint8_t>();
      return decoded;
    }
    for (uint32_t a = 0; a < axis_count && m > 0; ++a) {
      if (scratch.start(a).raw() != previous_end[a]) {
        blob_ = Span<const uint8_t>();
        return CorruptAt(error, PlanField::kJoin, m, a, offset);
      }
    }
    for (uint32_t a = 0; a < axis_count; ++a) previous_end[a] = scratch.end(a).raw();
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
  const size_t bad_total = offset != crc_offset           ? offset
                           : ticks != h.total_ticks       ? 24
                           : max_pieces != h.max_pieces   ? 32
                           : max_spans != h.max_spans     ? 36
                           : max_entries != h.max_entries ? 40
                                                          : 0;
  if (bad_total != 0) {
    blob_ = Span<const uint8_t>();
    return Corrupt(error, PlanField::kTotals, 0, bad_total);
  }
  open_ = true;
  Rewind();
  return Status::Ok();
}

Status PlanReader::OpenStream(PlanByteSource& source, PlanError* error) {
  open_ = false;
  blob_ = Span<const uint8_t>();
  source_ = nullptr;
  streamed_next_ = nullptr;
  const Status header = source.Require(0, kPlanHeaderBytes);
  if (!header.ok()) return SourceFail(error, header, 0, 0);
  PlanHeader& h = header_;  // as in Open
  GLIDEPATH_TRY(ReadHeaderStart(source.window(), &h, error));
  if (h.total_bytes < kPlanHeaderBytes + kPlanChecksumBytes) {
    return Corrupt(error, PlanField::kSize, 0, 8);
  }
  // The axis records follow the header; the axis count is checked as they are read.
  const size_t axes_end = kPlanHeaderBytes + kMaxPlanAxes * kPlanAxisBytes;
  const Status axes = source.Require(0, axes_end < h.total_bytes ? axes_end : h.total_bytes);
  if (!axes.ok()) return SourceFail(error, axes, 0, kPlanHeaderBytes);
  GLIDEPATH_TRY(ReadHeaderFields(source.window(), &h, source.kept().axes, error));
  first_move_offset_ = kPlanHeaderBytes + size_t{h.axis_count} * kPlanAxisBytes;
  source_ = &source;
  streamed_next_ = &PlanReader::NextStreamedMove;
  open_ = true;
  Rewind();
  return Status::Ok();
}

PlanAxis PlanReader::axis(uint32_t i) const {
  GLIDEPATH_ASSERT(open_ && i < header_.axis_count);
  if (source_ != nullptr) return source_->kept().axes[i];
  return LoadAxisRecord(blob_.data() + kPlanHeaderBytes + size_t{i} * kPlanAxisBytes);
}

void PlanReader::Rewind() {
  next_offset_ = first_move_offset_;
  next_move_ = 0;
}

Status PlanReader::NextMove(MoveStorage& out, PlanError* error) {
  if (!open_) return Status::InvalidArgument();
  if (streamed_next_ != nullptr) return streamed_next_(*this, out, error);
  if (next_move_ >= header_.move_count) return Status::Empty();
  size_t record_bytes = 0;
  GLIDEPATH_TRY(DecodeMove(next_offset_, next_move_, out, &record_bytes, error));
  next_offset_ += record_bytes;
  ++next_move_;
  return Status::Ok();
}

Status PlanReader::ReadRun(const MoveStorage& move, uint32_t run, PlanRun* out) const {
  if (run >= move.run_count()) return Status::OutOfRange();
  const size_t runs_at = static_cast<size_t>(move.runs_ - blob_.data());
  return ReadRunAt(blob_, runs_at + static_cast<size_t>(run) * kPlanRunBytes, out);
}

Status PlanReader::CheckRuns(size_t runs_at, uint32_t count, uint32_t ticks, uint32_t index,
                             uint64_t* segments, PlanError* error) const {
  uint64_t run_ticks = 0, run_segments = 0;
  for (uint32_t i = 0; i < count; ++i) {
    PlanRun run;
    if (!ReadRunAt(blob_, runs_at + static_cast<size_t>(i) * kPlanRunBytes, &run).ok()) {
      return CorruptAt(error, PlanField::kRuns, index, i, runs_at);
    }
    run_ticks += uint64_t{run.segment_ticks} * run.count;
    run_segments += run.count;
    if (run_ticks > ticks) return CorruptAt(error, PlanField::kRuns, index, i, runs_at);
  }
  if (run_ticks != ticks) return CorruptAt(error, PlanField::kRuns, index, count, runs_at);
  *segments = run_segments;
  return Status::Ok();
}

uint32_t PlanReader::TimingFieldError(const MoveFrame& f) {
  return f.ticks < 1 || f.ticks > kMaxPlanTicks ? 4
         : f.dwell > kMaxPlanTicks              ? 8
         : f.trigger > f.dwell                  ? 12
                                                : 0;
}

void PlanReader::StoreMoveFrame(const MoveFrame& f, uint32_t index, size_t runs_at,
                                PlanMoveKind kind, MoveStorage& out) const {
  out.index_ = index;
  out.ticks_ = f.ticks;
  out.dwell_ticks_ = f.dwell;
  out.trigger_ticks_ = f.trigger;
  out.run_count_ = f.runs;
  out.runs_ = blob_.data() + runs_at;
  out.kind_ = kind;
  out.axis_count_ = static_cast<uint8_t>(header_.axis_count);
}

Status PlanReader::DecodeMove(size_t offset, uint32_t index, MoveStorage& out, size_t* record_bytes,
                              PlanError* error) const {
  ByteReader r(blob_);
  if (!r.Seek(offset).ok()) return Corrupt(error, PlanField::kMoveRecord, index, offset);
  // The fixed header, its bounds checked once by the reader, then loaded field by field.
  if (!r.Skip(kPlanMoveHeaderBytes).ok())
    return Corrupt(error, PlanField::kMoveRecord, index, offset);
  const uint8_t* frame = blob_.data() + offset;
  MoveFrame f;
  uint32_t* const words[] = {&f.bytes,  &f.ticks, &f.dwell,   &f.trigger,
                             &f.pieces, &f.spans, &f.entries, &f.runs};
  for (uint32_t* word : words) {
    *word = LoadU32LE(frame);
    frame += 4;
  }
  f.profile_type = frame[0];
  f.kind = frame[1];
  f.profile_pieces = static_cast<uint16_t>(frame[2] | frame[3] << 8);
  f.reserved = LoadU32LE(frame + 4);
  if (f.kind == kPlanMoveKindSegments)
    return DecodeSegmentsMove(offset, index, f, out, record_bytes, error);
  const uint32_t bytes = f.bytes, ticks = f.ticks, pieces = f.pieces, spans = f.spans,
                 entries = f.entries, runs = f.runs, reserved32 = f.reserved;
  const uint8_t profile_type = f.profile_type, reserved8 = f.kind;
  const uint16_t profile_pieces = f.profile_pieces;
  const uint32_t axes = header_.axis_count;
  // The size the counts imply, in 64 bits so that no count can wrap it.
  const uint64_t implied =
      kPlanMoveHeaderBytes + uint64_t{pieces} * axes * kPlanCurveRecordBytes +
      uint64_t{spans} * kPlanSpanRecordBytes + uint64_t{entries} * kPlanEntryRecordBytes +
      uint64_t{profile_pieces} * kPlanProfilePieceBytes + uint64_t{runs} * kPlanRunBytes;
  if (implied != bytes || bytes > blob_.size() - offset)
    return Corrupt(error, PlanField::kMoveRecord, index, offset);
  // The field that is wrong, by its byte in the record.
  const uint32_t bad_timing = TimingFieldError(f);
  const uint32_t bad_field = bad_timing != 0      ? bad_timing
                             : pieces < 1         ? 16
                             : spans < 1          ? 20
                             : runs < 1           ? 28
                             : reserved8 != 0     ? 33
                             : profile_pieces < 1 ? 34
                             : reserved32 != 0    ? 36
                                                  : 0;
  if (bad_field != 0) return Corrupt(error, PlanField::kMoveRecord, index, offset + bad_field);

  // Curve and table records stay in the blob: views over them, checked where they lie, then the
  // joins between the curve's pieces.
  const size_t curve_at = r.position();
  const size_t curve_bytes = size_t{pieces} * axes * kPlanCurveRecordBytes;
  if (!r.Skip(curve_bytes).ok()) return Corrupt(error, PlanField::kCurve, index, curve_at);
  Curve checked_curve;
  if (!Curve::OverRecords(CurveDesc{pieces, axes}, blob_.data() + curve_at, &checked_curve).ok())
    return Corrupt(error, PlanField::kCurve, index, curve_at);
  for (uint32_t p = 0; p + 1 < pieces; ++p) {
    for (uint32_t a = 0; a < axes; ++a) {
      const PositionQ32_32 end =
          EvaluatePosition(checked_curve.coeffs(p, a), UnitQ2_30::FromRaw(kUnitOneRaw));
      const PositionQ32_32 start =
          EvaluatePosition(checked_curve.coeffs(p + 1, a), UnitQ2_30::FromRaw(0));
      if (end != start) return CorruptAt(error, PlanField::kCurve, index, p + 1, curve_at);
    }
  }

  const size_t table_at = r.position();
  const size_t span_bytes = size_t{spans} * kPlanSpanRecordBytes;
  const size_t entry_bytes = size_t{entries} * kPlanEntryRecordBytes;
  if (!r.Skip(span_bytes + entry_bytes).ok())
    return Corrupt(error, PlanField::kTable, index, table_at);
  ArcTable table;
  const uint8_t* const spans_in_blob = blob_.data() + table_at;
  if (!ArcTable::OverRecords(spans_in_blob, spans, spans_in_blob + span_bytes, entries, pieces,
                             &table)
           .ok())
    return Corrupt(error, PlanField::kTable, index, table_at);

  // The profile stays in the blob: a view over its records, checked where they lie.
  const size_t profile_at = r.position();
  const size_t profile_bytes = size_t{profile_pieces} * kPlanProfilePieceBytes;
  if (!r.Skip(profile_bytes).ok()) return Corrupt(error, PlanField::kProfile, index, profile_at);
  const ProfileView profile = ProfileView::OverRecords(static_cast<ProfileType>(profile_type),
                                                       blob_.subspan(profile_at, profile_bytes));
  if (!ValidateProfile(profile).ok()) return Corrupt(error, PlanField::kProfile, index, profile_at);

  // Runs stay in the blob; here they are only checked to add up to the move's ticks.
  const size_t runs_at = r.position();
  uint64_t segments = 0;
  GLIDEPATH_TRY(CheckRuns(runs_at, runs, ticks, index, &segments, error));

  StoreMoveFrame(f, index, runs_at, PlanMoveKind::kCurve, out);
  out.segment_count_ = 0;
  out.curve_ = checked_curve;
  out.profile_ = profile;
  out.table_ = table;
  *record_bytes = bytes;
  return Status::Ok();
}

// A move's start and end are read where they lie rather than held: 16 bytes an axis less RAM.
// One function for both ends (at_end: 0 or 1), so that the core carries one copy.
PositionQ32_32 MoveStorage::Endpoint(uint32_t axis, uint32_t at_end) const {
  GLIDEPATH_ASSERT(axis < axis_count_);
  if (kind_ == PlanMoveKind::kSegments) {
    const size_t knot = size_t{segment_count_ * at_end} * axis_count_ + axis;
    return PositionQ32_32::FromRaw(LoadI64LE(knots() + knot * kPlanKnotBytes));
  }
  return EvaluatePosition(curve_.coeffs((curve_.piece_count() - 1) * at_end, axis),
                          UnitQ2_30::FromRaw(static_cast<int32_t>(kUnitOneRaw * at_end)));
}

}  // namespace glidepath
