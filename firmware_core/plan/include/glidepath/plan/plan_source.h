// PlanByteSource: where a streamed plan's bytes come from, and the chunk framing of plan.bin on a
// link.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/plan/plan_format.h"

namespace glidepath {

// What the reader of a streamed plan keeps of bytes that have left the window: the axis limits
// (read with the header, which the first move releases) and where the move before ended (its
// records are released when the next move is asked for, which may take several calls). The
// source holds it, so that a runner of a whole blob, which reads both where they lie, has none.
struct PlanStreamKept {
  PlanAxis axes[kMaxPlanAxes];
  PositionQ32_32 previous_end[kMaxPlanAxes];
};

// A plan reaches PlanRunner in one of two ways: the whole blob in memory or flash (a Span, read
// in place: PlanRunner::Load, today's case, untouched by this interface), or bytes that arrive
// while the program runs (PlanRunner::LoadStream over a PlanByteSource, such as ChunkStream). A
// source keeps a window of the plan's bytes, [window_offset(), window_offset() + window().size()),
// in a bounded buffer; the reader asks for the bytes of the move it is about to read and gives
// back those it has finished with. A move must lie whole in the window while it runs: a move
// record that cannot fit the buffer is refused (kOutOfRange), never read piecewise.
class PlanByteSource {
 public:
  // Makes plan bytes [offset, offset + count) available in window(), taking what has arrived
  // from the link (never waiting for it). `offset` is at or past the last Release().
  // Returns:
  //   kOk           they are in window()
  //   kUnavailable  not arrived yet: ask again later (the link is late; nothing is lost)
  //   kOutOfRange   the bytes (with the chunk that carries their end) cannot fit the buffer: such
  //                 a move can never be read
  //   kCorruptData  the link delivered a bad chunk or ended early (the source says which); final
  //   kInvalidArgument  `offset` lies before the last Release()
  [[nodiscard]] virtual Status Require(size_t offset, size_t count) = 0;
  // The bytes before `offset` are no longer needed (their views are dead from now on); `offset`
  // is at most the end of the window.
  virtual void Release(size_t offset) = 0;
  // Takes what has arrived while the buffer has room, so that the next move is there before it
  // is needed. Returns: kOk; kCorruptData as for Require.
  [[nodiscard]] virtual Status Prefetch() = 0;
  // The bytes buffered now, and the plan offset of their first byte.
  virtual Span<const uint8_t> window() const = 0;
  virtual size_t window_offset() const = 0;
  // Whether the stream ended after exactly `total_bytes` plan bytes whose CRC-32 (the plan's
  // last four bytes, over all before them) holds; call once those bytes are Require()d.
  virtual bool EndsIntactAt(size_t total_bytes) const = 0;
  // The reader's keepings (PlanStreamKept), the source's for as long as the plan is read.
  virtual PlanStreamKept& kept() = 0;

 protected:
  ~PlanByteSource() = default;  // not deleted through the interface (no heap in the core)
};

// The chunk framing: plan.bin cut into chunks for a link (UART, USB, a file on an SD card), each
// checked on its own. All little-endian; a stream is chunks back to back, in plan order:
//
//   0  magic "GPCK"
//   4  u32 plan offset of the payload's first byte (the previous chunk's offset + its length;
//      0 for the first chunk)
//   8  u16 payload length L (1 .. 65535; at most the receiver's buffer)
//   10 u16 flags: bit 0 set on the last chunk (the one whose payload ends the plan), others 0
//   12 u32 CRC-32 (plan.bin's CRC) of bytes 0..11 and the payload
//   16 the payload: L bytes of plan.bin
//
// `glidepath chunk PLAN.bin -o DIR` writes DIR/plan.chunks in this framing.
inline constexpr uint8_t kChunkMagic[4] = {'G', 'P', 'C', 'K'};
inline constexpr size_t kChunkHeaderBytes = 16;
inline constexpr size_t kChunkCrcAt = 12;
inline constexpr size_t kMaxChunkPayload = 65535;
inline constexpr uint16_t kChunkFlagLast = 1;

// Why a chunk stream stopped. Every fault is final: a stream does not resynchronise.
enum class ChunkFault : uint8_t {
  kNone = 0,
  kMagic,      // a chunk header without "GPCK", or with unknown flags: the link lost its framing
  kLength,     // a payload length of 0, or larger than the buffer
  kOffset,     // a chunk that does not continue the plan where the last one ended (lost, repeated)
  kCrc,        // a chunk whose CRC-32 fails (corrupted, or cut short and followed by more bytes)
  kTruncated,  // the link ended inside a chunk, or before the plan's last byte
};

// A stable lower-case name for messages ("crc", "truncated", ...).
const char* ChunkFaultName(ChunkFault fault);

}  // namespace glidepath
