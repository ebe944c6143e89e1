// PlanReader over a PlanByteSource: a plan read move by move as its chunks arrive.
#include "glidepath/base/byte_reader.h"
#include "glidepath/plan/plan_reader.h"
#include "plan_reader_fail.h"

namespace glidepath {

namespace {

// The source's failure as a plan error at `offset`: a chunk fault, a move too large for the
// buffer, or (passed on as it is) bytes that have not arrived yet.
Status SourceFail(PlanError* error, Status status, uint32_t move, size_t offset) {
  if (status == Status::Unavailable()) return status;
  const PlanField field = status == Status::OutOfRange() ? PlanField::kCapacity : PlanField::kChunk;
  return Fail(error, status, field, move, 0, offset);
}

}  // namespace

Status PlanReader::OpenStream(PlanByteSource& source, PlanError* error) {
  open_ = false;
  blob_ = Span<const uint8_t>();
  source_ = nullptr;
  streamed_next_ = nullptr;
  const Status header = source.Require(0, kPlanHeaderBytes);
  if (!header.ok()) return SourceFail(error, header, 0, 0);
  ByteReader start(source.window());
  PlanHeader h;
  GLIDEPATH_TRY(ReadHeaderStart(start, &h, error));
  if (h.total_bytes < kPlanHeaderBytes + kPlanChecksumBytes) {
    return Fail(error, Status::CorruptData(), PlanField::kSize, 0, 0, 8);
  }
  // The axis records follow the header; the axis count is checked as they are read.
  const size_t axes_end = kPlanHeaderBytes + kMaxPlanAxes * kPlanAxisBytes;
  const Status axes = source.Require(0, axes_end < h.total_bytes ? axes_end : h.total_bytes);
  if (!axes.ok()) return SourceFail(error, axes, 0, kPlanHeaderBytes);
  ByteReader r(source.window());
  GLIDEPATH_TRY(r.Seek(start.position()));
  GLIDEPATH_TRY(ReadHeaderFields(r, &h, error));
  header_ = h;
  first_move_offset_ = r.position();
  source_ = &source;
  streamed_next_ = &PlanReader::NextStreamedMove;
  open_ = true;
  Rewind();
  return Status::Ok();
}

Status PlanReader::NextStreamedMove(PlanReader& self, MoveStorage& out, PlanError* error) {
  if (self.next_move_ >= self.header_.move_count) return Status::Empty();
  PlanByteSource& source = *self.source_;
  const Status corrupt = Status::CorruptData();
  const size_t at = self.next_offset_;
  const uint32_t index = self.next_move_;
  const bool final_move = index + 1 == self.header_.move_count;
  if (at + kPlanMoveHeaderBytes > self.header_.total_bytes) {
    return Fail(error, corrupt, PlanField::kMoveRecord, index, 0, at);
  }
  source.Release(at);  // the move before is finished with: its views die here
  Status got = source.Require(at, kPlanMoveHeaderBytes);
  if (!got.ok()) return SourceFail(error, got, index, at);
  const uint32_t bytes = LoadU32LE(source.window().data() + (at - source.window_offset()));
  if (bytes < kPlanMoveHeaderBytes || bytes > self.header_.total_bytes - at) {
    return Fail(error, corrupt, PlanField::kMoveRecord, index, 0, at);
  }
  // The last move waits for the plan's CRC too, so that the stream's end is checked with it.
  got = source.Require(at, size_t{bytes} + (final_move ? kPlanChecksumBytes : 0));
  if (!got.ok()) return SourceFail(error, got, index, at);

  PositionQ32_32 previous_end[kMaxPlanAxes];
  for (uint32_t a = 0; a < self.header_.axis_count; ++a) previous_end[a] = out.end(a);
  self.blob_ = source.window();
  size_t record_bytes = 0;
  const Status decoded = self.DecodeMove(at - source.window_offset(), index, out, &record_bytes, error);
  if (!decoded.ok()) {
    if (error != nullptr) error->byte_offset += static_cast<uint32_t>(source.window_offset());
    return decoded;
  }
  for (uint32_t a = 0; a < self.header_.axis_count && index > 0; ++a) {
    if (out.start(a) != previous_end[a]) return Fail(error, corrupt, PlanField::kJoin, index, a, at);
  }
  if (final_move && (at + record_bytes + kPlanChecksumBytes != self.header_.total_bytes ||
                     !source.EndsIntactAt(self.header_.total_bytes))) {
    return Fail(error, corrupt, PlanField::kChecksum, index, 0, at + record_bytes);
  }
  self.next_offset_ = at + record_bytes;
  ++self.next_move_;
  // The next move's chunks come in behind this one while it runs; a fault found here is
  // reported by the next Require, when those bytes are needed.
  source.Prefetch().IgnoreError();
  return Status::Ok();
}

}  // namespace glidepath
