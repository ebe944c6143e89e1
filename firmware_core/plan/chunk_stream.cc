// ChunkStream: chunks read from a link into a bounded buffer, each checked before its bytes count.
#include "glidepath/plan/chunk_stream.h"

#include "glidepath/base/assert.h"
#include "glidepath/base/byte_reader.h"

namespace glidepath {

const char* ChunkFaultName(ChunkFault fault) {
  switch (fault) {
    case ChunkFault::kNone:
      return "none";
    case ChunkFault::kMagic:
      return "magic";
    case ChunkFault::kLength:
      return "length";
    case ChunkFault::kOffset:
      return "offset";
    case ChunkFault::kCrc:
      return "crc";
    case ChunkFault::kTruncated:
      return "truncated";
  }
  return "unknown";
}

Status ChunkStream::Fault(ChunkFault fault) {
  fault_ = fault;
  fault_offset_ = base_ + fill_;
  return Status::CorruptData();
}

Status ChunkStream::ReadHeader(bool* waiting) {
  while (header_got_ < kChunkHeaderBytes) {
    size_t got = 0;
    if (!link_->Read(header_ + header_got_, kChunkHeaderBytes - header_got_, &got).ok()) {
      link_ended_ = true;
      if (header_got_ > 0) return Fault(ChunkFault::kTruncated);
      *waiting = true;  // ended between chunks: Require decides whether bytes are missing
      return Status::Ok();
    }
    GLIDEPATH_ASSERT(got <= kChunkHeaderBytes - header_got_);
    if (got == 0) {
      *waiting = true;
      return Status::Ok();
    }
    header_got_ += got;
  }
  for (size_t i = 0; i < sizeof(kChunkMagic); ++i) {
    if (header_[i] != kChunkMagic[i]) return Fault(ChunkFault::kMagic);
  }
  const uint32_t offset = LoadU32LE(header_ + 4);
  payload_bytes_ = static_cast<size_t>(header_[8]) | static_cast<size_t>(header_[9]) << 8;
  flags_ = static_cast<uint16_t>(header_[10] | header_[11] << 8);
  chunk_crc_ = LoadU32LE(header_ + kChunkCrcAt);
  if ((flags_ & ~kChunkFlagLast) != 0) return Fault(ChunkFault::kMagic);
  if (payload_bytes_ == 0 || payload_bytes_ > storage_.size()) return Fault(ChunkFault::kLength);
  if (offset != base_ + fill_) return Fault(ChunkFault::kOffset);
  return Status::Ok();
}

// Reads the payload of the chunk whose header is in, as far as the link has it. Returns: kOk
// (*complete when all of it is in); kCorruptData when the link ends inside it.
Status ChunkStream::ReadPayload(bool* complete) {
  uint8_t* payload = storage_.data() + fill_;
  while (payload_got_ < payload_bytes_) {
    size_t got = 0;
    if (!link_->Read(payload + payload_got_, payload_bytes_ - payload_got_, &got).ok()) {
      link_ended_ = true;
      return Fault(ChunkFault::kTruncated);
    }
    GLIDEPATH_ASSERT(got <= payload_bytes_ - payload_got_);
    if (got == 0) return Status::Ok();
    payload_got_ += got;
  }
  *complete = true;
  return Status::Ok();
}

Status ChunkStream::Pump(bool* progress) {
  *progress = false;
  if (fault_ != ChunkFault::kNone) return Status::CorruptData();
  while (!last_seen_ && !link_ended_) {
    bool waiting = false;
    GLIDEPATH_TRY(ReadHeader(&waiting));
    if (waiting) return Status::Ok();
    if (storage_.size() - fill_ < payload_bytes_)
      return Status::Ok();  // no room: the link holds it
    bool complete = false;
    GLIDEPATH_TRY(ReadPayload(&complete));
    if (!complete) return Status::Ok();
    const Span<const uint8_t> payload(storage_.data() + fill_, payload_bytes_);
    Crc32 crc;
    crc.Update(Span<const uint8_t>(header_, kChunkCrcAt));
    crc.Update(payload);
    if (crc.Value() != chunk_crc_) return Fault(ChunkFault::kCrc);
    plan_crc_.Update(payload);
    fill_ += payload_bytes_;
    last_seen_ = (flags_ & kChunkFlagLast) != 0;
    header_got_ = payload_got_ = payload_bytes_ = 0;
    ++chunks_;
    *progress = true;
  }
  return Status::Ok();
}

Status ChunkStream::Require(size_t offset, size_t count) {
  if (fault_ != ChunkFault::kNone) return Status::CorruptData();
  if (offset < base_) return Status::InvalidArgument();  // released already: a stream is read once
  const size_t from = offset - base_;
  if (count > storage_.size() || from > storage_.size() - count) return Status::OutOfRange();
  for (;;) {
    if (from + count <= fill_) return Status::Ok();
    bool progress = false;
    GLIDEPATH_TRY(Pump(&progress));
    if (progress) continue;
    if (last_seen_ || link_ended_) return Fault(ChunkFault::kTruncated);
    // The chunk that carries the bytes' end cannot fit beside them: it never will.
    if (header_got_ == kChunkHeaderBytes && storage_.size() - fill_ < payload_bytes_)
      return Status::OutOfRange();
    return Status::Unavailable();
  }
}

void ChunkStream::Release(size_t offset) {
  GLIDEPATH_ASSERT(offset >= base_ && offset - base_ <= fill_);
  const size_t drop = offset - base_;
  if (drop == 0) return;
  // The checked bytes kept and the part of a payload read so far move to the front.
  const size_t keep = fill_ - drop + payload_got_;
  for (size_t i = 0; i < keep; ++i) storage_[i] = storage_[drop + i];
  base_ = offset;
  fill_ -= drop;
}

Status ChunkStream::Prefetch() {
  bool progress = false;
  return Pump(&progress);
}

bool ChunkStream::EndsIntactAt(size_t total_bytes) const {
  return fault_ == ChunkFault::kNone && last_seen_ && base_ + fill_ == total_bytes &&
         plan_crc_.Value() == kCrc32Residue;
}

}  // namespace glidepath
