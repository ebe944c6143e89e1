// PlanReader over a PlanByteSource: a plan read move by move as its chunks arrive.
#include "glidepath/base/byte_reader.h"
#include "glidepath/plan/plan_reader.h"
#include "plan_reader_fail.h"

namespace glidepath {

Status PlanReader::NextStreamedMove(PlanReader& self, MoveStorage& out, PlanError* error) {
  if (self.next_move_ >= self.header_.move_count) return Status::Empty();
  PlanByteSource& source = *self.source_;
  const size_t at = self.next_offset_;
  const uint32_t index = self.next_move_;
  const bool final_move = index + 1 == self.header_.move_count;
  if (at + kPlanMoveHeaderBytes > self.header_.total_bytes) {
    return Corrupt(error, PlanField::kMoveRecord, index, at);
  }
  source.Release(at);  // the move before is finished with: its views die here
  Status got = source.Require(at, kPlanMoveHeaderBytes);
  if (!got.ok()) return SourceFail(error, got, index, at);
  const uint32_t bytes = LoadU32LE(source.window().data() + (at - source.window_offset()));
  if (bytes < kPlanMoveHeaderBytes || bytes > self.header_.total_bytes - at) {
    return Corrupt(error, PlanField::kMoveRecord, index, at);
  }
  // The last move waits for the plan's CRC too, so that the stream's end is checked with it.
  got = source.Require(at, size_t{bytes} + (final_move ? kPlanChecksumBytes : 0));
  if (!got.ok()) return SourceFail(error, got, index, at);

  // Where the move before ended was kept when it was read: its records may be gone by now.
  PositionQ32_32* const previous_end = source.kept().previous_end;
  self.blob_ = source.window();
  size_t record_bytes = 0;
  const Status decoded =
      self.DecodeMove(at - source.window_offset(), index, out, &record_bytes, error);
  if (!decoded.ok()) {
    if (error != nullptr) error->byte_offset += static_cast<uint32_t>(source.window_offset());
    return decoded;
  }
  for (uint32_t a = 0; a < self.header_.axis_count && index > 0; ++a) {
    if (out.start(a) != previous_end[a]) return CorruptAt(error, PlanField::kJoin, index, a, at);
  }
  if (final_move && (at + record_bytes + kPlanChecksumBytes != self.header_.total_bytes ||
                     !source.EndsIntactAt(self.header_.total_bytes))) {
    return Corrupt(error, PlanField::kChecksum, index, at + record_bytes);
  }
  for (uint32_t a = 0; a < self.header_.axis_count; ++a) previous_end[a] = out.end(a);
  self.next_offset_ = at + record_bytes;
  ++self.next_move_;
  // The next move's chunks come in behind this one while it runs; a fault found here is
  // reported by the next Require, when those bytes are needed.
  source.Prefetch().IgnoreError();
  return Status::Ok();
}

}  // namespace glidepath
