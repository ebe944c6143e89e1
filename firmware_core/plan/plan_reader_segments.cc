// PlanReader for segments moves: the fitted-segment record's checks, and its knots read in place.
#include "glidepath/base/byte_reader.h"
#include "glidepath/plan/plan_reader.h"
#include "glidepath/segment/axis_cubic.h"
#include "plan_reader_fail.h"

namespace glidepath {

namespace {

// Reads one knot at `offset`. Returns: kOk; kCorruptData when it lies past the blob or beyond the
// format's bounds (a position of kMaxPositionRaw or more, a velocity of kMaxStepRaw or more).
Status ReadKnotAt(Span<const uint8_t> blob, size_t offset, PlanKnot* out) {
  if (offset > blob.size() || blob.size() - offset < kPlanKnotBytes) return Status::CorruptData();
  const int64_t position = LoadI64LE(blob.data() + offset);
  const int64_t velocity = LoadI64LE(blob.data() + offset + 8);
  // Written as two comparisons each, so that INT64_MIN needs no negation.
  if (position >= kMaxPositionRaw || position <= -kMaxPositionRaw) return Status::CorruptData();
  if (velocity >= kMaxStepRaw || velocity <= -kMaxStepRaw) return Status::CorruptData();
  out->position = PositionQ32_32::FromRaw(position);
  out->velocity = VelocityQ32_32::FromRaw(velocity);
  return Status::Ok();
}

}  // namespace

Status PlanReader::DecodeSegmentsMove(size_t offset, uint32_t index, const MoveFrame& f,
                                      MoveStorage& out, size_t* record_bytes,
                                      PlanError* error) const {
  const uint32_t axes = header_.axis_count;
  // The size the counts imply, in 64 bits so that no count can wrap it.
  const uint64_t implied = kPlanMoveHeaderBytes + uint64_t{f.runs} * kPlanRunBytes +
                           (uint64_t{f.pieces} + 1) * axes * kPlanKnotBytes;
  if (implied != f.bytes || f.bytes > blob_.size() - offset) {
    return Corrupt(error, PlanField::kMoveRecord, index, offset);
  }
  // The field that is wrong, by its byte in the record (field 16 is the segment count N).
  const uint32_t bad_timing = TimingFieldError(f);
  const uint32_t bad_field = bad_timing != 0         ? bad_timing
                             : f.pieces < 1          ? 16
                             : f.spans != 0          ? 20
                             : f.entries != 0        ? 24
                             : f.runs < 1            ? 28
                             : f.profile_type != 0   ? 32
                             : f.profile_pieces != 0 ? 34
                             : f.reserved != 0       ? 36
                                                     : 0;
  if (bad_field != 0) return Corrupt(error, PlanField::kMoveRecord, index, offset + bad_field);

  const size_t runs_at = offset + kPlanMoveHeaderBytes;
  uint64_t segments = 0;
  GLIDEPATH_TRY(CheckRuns(runs_at, f.runs, f.ticks, index, &segments, error));
  if (segments != f.pieces) return Corrupt(error, PlanField::kMoveRecord, index, offset + 16);

  // Every knot within the format's bounds, each error naming its own knot's byte.
  const size_t knots_at = runs_at + size_t{f.runs} * kPlanRunBytes;
  const uint64_t knots = (uint64_t{f.pieces} + 1) * axes;
  for (uint64_t k = 0; k < knots; ++k) {
    const size_t at = knots_at + static_cast<size_t>(k) * kPlanKnotBytes;
    PlanKnot knot;
    if (!ReadKnotAt(blob_, at, &knot).ok()) {
      return CorruptAt(error, PlanField::kSegments, index, static_cast<uint32_t>(k), at);
    }
  }

  StoreMoveFrame(f, index, runs_at, PlanMoveKind::kSegments, out);
  out.segment_count_ = f.pieces;
  out.curve_ = Curve();
  out.table_ = ArcTable();
  out.profile_ = ProfileView();
  *record_bytes = f.bytes;
  return Status::Ok();
}

Status PlanReader::ReadKnot(const MoveStorage& move, uint32_t knot, uint32_t axis,
                            PlanKnot* out) const {
  if (move.kind() != PlanMoveKind::kSegments) return Status::InvalidArgument();
  if (knot > move.segment_count() || axis >= header_.axis_count) return Status::OutOfRange();
  const size_t at = static_cast<size_t>(move.knots() - blob_.data()) +
                    (size_t{knot} * header_.axis_count + axis) * kPlanKnotBytes;
  return ReadKnotAt(blob_, at, out);
}

}  // namespace glidepath
