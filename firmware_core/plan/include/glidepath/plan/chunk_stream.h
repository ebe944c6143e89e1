// ChunkStream: a plan arriving in checked chunks from a link, held in a bounded buffer.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/plan/crc32.h"
#include "glidepath/plan/plan_source.h"

namespace glidepath {

// The link the chunks arrive on, as a byte stream (plan_source.h's framing). A firmware
// implements it over its UART's receive ring, a USB endpoint or a file on an SD card.
class ChunkLink {
 public:
  // Copies up to `max` bytes that have arrived into `out`, without waiting. Not reading is the
  // back-pressure: the sender (or the link's flow control) holds the rest.
  // Returns:
  //   kOk     *got bytes copied (0 when none has arrived yet)
  //   kEmpty  the link has ended: no byte will come again
  [[nodiscard]] virtual Status Read(uint8_t* out, size_t max, size_t* got) = 0;

 protected:
  ~ChunkLink() = default;
};

// A PlanByteSource over a ChunkLink. Each chunk is read into the free end of the buffer, checked
// (magic, length, offset, CRC-32) and only then added to the window; a chunk waits in the link
// until the buffer has room for its payload. The buffer is the caller's (`storage`, any size that
// holds the largest move record and one chunk's payload; twice the largest move keeps the next
// move arriving while one runs). Work per call is bounded by the buffer's size. Not thread-safe:
// everything runs in the planner stage's context (the main loop).
class ChunkStream final : public PlanByteSource {
 public:
  ChunkStream(Span<uint8_t> storage, ChunkLink& link) : storage_(storage), link_(&link) {}
  ChunkStream(const ChunkStream&) = delete;
  ChunkStream& operator=(const ChunkStream&) = delete;

  // PlanByteSource (plan_source.h). A fault, once seen, is returned by every later call. A
  // stream carries one plan, read once: Require before the last Release is kInvalidArgument.
  [[nodiscard]] Status Require(size_t offset, size_t count) override;
  void Release(size_t offset) override;
  [[nodiscard]] Status Prefetch() override;
  Span<const uint8_t> window() const override {
    return Span<const uint8_t>(storage_.data(), fill_);
  }
  size_t window_offset() const override { return base_; }
  bool EndsIntactAt(size_t total_bytes) const override;
  PlanStreamKept& kept() override { return kept_; }

  // Why the stream stopped (kNone while it is good), the plan offset at which the faulty chunk
  // starts, and the chunks accepted so far.
  ChunkFault fault() const { return fault_; }
  size_t fault_offset() const { return fault_offset_; }
  uint32_t chunks() const { return chunks_; }

 private:
  // Reads what the link has, chunk by chunk, while the buffer has room. Returns: kOk (with
  // *progress when a chunk was added); kCorruptData on a fault.
  Status Pump(bool* progress);
  Status ReadHeader(bool* waiting);
  Status ReadPayload(bool* complete);
  Status Fault(ChunkFault fault);

  Span<uint8_t> storage_;
  ChunkLink* link_;
  size_t base_ = 0;  // plan offset of storage_[0]
  size_t fill_ = 0;  // checked bytes in storage_
  uint8_t header_[kChunkHeaderBytes] = {};
  size_t header_got_ = 0;
  size_t payload_bytes_ = 0;  // of the chunk being read (its header complete)
  size_t payload_got_ = 0;    // read so far, at storage_[fill_ ..]
  uint16_t flags_ = 0;
  uint32_t chunk_crc_ = 0;
  Crc32 plan_crc_;  // over every accepted payload byte, the plan's own CRC included
  bool last_seen_ = false;
  bool link_ended_ = false;
  ChunkFault fault_ = ChunkFault::kNone;
  size_t fault_offset_ = 0;
  uint32_t chunks_ = 0;
  PlanStreamKept kept_;
};

}  // namespace glidepath
