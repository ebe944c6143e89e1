// PlanReader: validates a plan blob once, then decodes it one move at a time.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/plan/move_storage.h"
#include "glidepath/plan/plan_error.h"
#include "glidepath/plan/plan_format.h"
#include "glidepath/plan/plan_source.h"

namespace glidepath {

class ByteReader;

// Reads a plan in place: the blob may sit in flash, at any alignment, and must outlive the
// reader. Nothing is trusted until Open() has checked all of it; a corrupt, truncated or
// inconsistent blob gets a status and never a read out of bounds.
class PlanReader {
 public:
  PlanReader() = default;

  // Checks the whole blob: size, magic, version, header, CRC-32, axis records, then every move
  // read into `scratch` (every record through its own Validate where it lies, the joins between
  // pieces and between moves, the runs), and finally the header's totals and maxima. On failure
  // the reader stays closed and `error` (when given) says where.
  // Returns:
  //   kOk
  //   kCorruptData  anything wrong with the blob
  [[nodiscard]] Status Open(Span<const uint8_t> blob, MoveStorage& scratch,
                            PlanError* error = nullptr);

  // Opens a plan that arrives through `source` (a ChunkStream: plan_source.h), which must outlive
  // the reader. Checks the header and the axis records; each move is checked when NextMove reads
  // it (every record, and its join to the move before), and the last one also checks that the
  // stream ended with the plan's size and its CRC-32 (so the header's totals are proven only
  // then: a plan cut short stops at the first move that is missing or bad).
  // Returns:
  //   kOk
  //   kUnavailable  the header has not arrived yet: call again
  //   kOutOfRange   the buffer cannot hold the header and the axis records (`error`: kCapacity)
  //   kCorruptData  a bad header, or a bad chunk (`error`: kChunk, the source says which fault)
  [[nodiscard]] Status OpenStream(PlanByteSource& source, PlanError* error = nullptr);

  bool is_open() const { return open_; }
  const PlanHeader& header() const { return header_; }
  // Axis i's limits, read in the blob's axis records (a streamed plan's: kept by the source).
  PlanAxis axis(uint32_t i) const;
  Span<const uint8_t> blob() const { return blob_; }
  // The source of a streamed plan (OpenStream), or null for a whole blob.
  const PlanByteSource* source() const { return source_; }

  // Back to the first move (a streamed plan: only before its first NextMove, which releases bytes).
  void Rewind();
  // The index of the move NextMove() decodes next.
  uint32_t next_move() const { return next_move_; }

  // Reads the next move into `out` (its views over the blob, validated again: flash is not
  // trusted to stay as Open saw it). Costs time proportional to the move's record, not the plan's.
  // On a streamed plan the views are over the source's buffer: the move before is released
  // first (its views die), and the move's record must lie whole in the buffer.
  // Returns:
  //   kOk
  //   kEmpty        every move has been read
  //   kCorruptData  only if the blob changed since Open; streamed: a bad move, a bad chunk
  //                 (`error`: kChunk), or a last move after which the plan's size or CRC fails
  //                 (`error`: kChecksum)
  //   kUnavailable  streamed: the move has not arrived yet; call again (nothing is consumed)
  //   kOutOfRange   streamed: the move's record (with the chunk that carries its end) cannot fit
  //                 the buffer (`error`: kCapacity at the move)
  //   kInvalidArgument  the reader is not open
  [[nodiscard]] Status NextMove(MoveStorage& out, PlanError* error = nullptr);

  // Run `run` (0 .. move.run_count() - 1) of a move decoded from this reader, in O(1).
  // Returns: kOk; kOutOfRange for a run index past the move's runs; kCorruptData when the run
  // is not 1..kMaxSegmentTicks ticks or has a zero count (never for a blob that passed Open).
  [[nodiscard]] Status ReadRun(const MoveStorage& move, uint32_t run, PlanRun* out) const;

  // Knot `knot` of axis `axis` of a segments move decoded from this reader, read in place in O(1):
  // knot 0 is the move's start, knot i (1 .. segment_count()) the end of its segment i - 1.
  // Returns: kOk; kInvalidArgument for a move that is not kSegments; kOutOfRange for a knot or
  // axis past the move's; kCorruptData when the knot is beyond the format's bounds (never for a
  // blob that passed Open).
  [[nodiscard]] Status ReadKnot(const MoveStorage& move, uint32_t knot, uint32_t axis,
                                PlanKnot* out) const;

 private:
  // A move record's fixed header, as read (DecodeMove sets every field; no initializers, so that
  // it is not zeroed first).
  struct MoveFrame {
    uint32_t bytes, ticks, dwell, trigger, pieces, spans, entries, runs;
    uint8_t profile_type, kind;
    uint16_t profile_pieces;
    uint32_t reserved;
  };

  // The header's fields from the magic to the total size, and from the tick rate through the
  // axis records (Open checks the CRC between the two), the axis limits also copied to `keep`
  // when given (a streamed plan's).
  Status ReadHeaderStart(Span<const uint8_t> bytes, PlanHeader* h, PlanError* error) const;
  Status ReadHeaderFields(Span<const uint8_t> bytes, PlanHeader* h, PlanAxis* keep,
                          PlanError* error) const;
  // NextMove on a streamed plan; reached through streamed_next_ only, so that a firmware that
  // never streams does not link it (--gc-sections).
  static Status NextStreamedMove(PlanReader& self, MoveStorage& out, PlanError* error);
  Status DecodeMove(size_t offset, uint32_t index, MoveStorage& out, size_t* record_bytes,
                    PlanError* error) const;
  // What both kinds of move check and store alike. TimingFieldError: the byte (in the record) of
  // the first timing field out of bounds (ticks 4, dwell 8, trigger 12), or 0 when all hold.
  static uint32_t TimingFieldError(const MoveFrame& frame);
  // Stores the frame's timing, the runs' place, the kind and the axis count into `out`.
  void StoreMoveFrame(const MoveFrame& frame, uint32_t index, size_t runs_at, PlanMoveKind kind,
                      MoveStorage& out) const;
  // The rest of a segments move (plan_reader_segments.cc), after its frame at `offset`.
  Status DecodeSegmentsMove(size_t offset, uint32_t index, const MoveFrame& frame, MoveStorage& out,
                            size_t* record_bytes, PlanError* error) const;
  // Validates runs [0, count) at `runs_at` against `ticks`; *segments gets the sum of their counts.
  Status CheckRuns(size_t runs_at, uint32_t count, uint32_t ticks, uint32_t index,
                   uint64_t* segments, PlanError* error) const;

  // No copy of the axis records: a whole blob's are read where they lie, a streamed plan's are
  // kept by its source (PlanStreamKept).
  Span<const uint8_t> blob_;  // streamed: the source's window when the current move was read
  PlanByteSource* source_ = nullptr;
  Status (*streamed_next_)(PlanReader&, MoveStorage&, PlanError*) = nullptr;
  PlanHeader header_{};
  size_t first_move_offset_ = 0;
  size_t next_offset_ = 0;
  uint32_t next_move_ = 0;
  bool open_ = false;
};

}  // namespace glidepath
