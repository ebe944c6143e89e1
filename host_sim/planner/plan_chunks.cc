// Plan chunks: the framing of firmware_core/plan/include/glidepath/plan/plan_source.h, written.
#include "glidepath/host/planner/plan_chunks.h"

#include <algorithm>
#include <stdexcept>

#include "glidepath/plan/crc32.h"
#include "glidepath/plan/plan_source.h"

namespace glidepath::host {

namespace {

void PutLE(std::vector<uint8_t>& out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>(value >> (8 * i)));
}

}  // namespace

std::vector<uint8_t> ChunkPlan(const std::vector<uint8_t>& blob, size_t payload_bytes) {
  if (payload_bytes < 1 || payload_bytes > kMaxChunkPayload)
    throw std::invalid_argument("chunk payload out of range");
  if (blob.empty() || blob.size() > UINT32_MAX)
    throw std::invalid_argument("plan size out of range");
  std::vector<uint8_t> out;
  out.reserve(blob.size() + (blob.size() / payload_bytes + 1) * kChunkHeaderBytes);
  for (size_t offset = 0; offset < blob.size(); offset += payload_bytes) {
    const size_t length = std::min(payload_bytes, blob.size() - offset);
    const size_t at = out.size();
    out.insert(out.end(), kChunkMagic, kChunkMagic + sizeof(kChunkMagic));
    PutLE(out, offset, 4);
    PutLE(out, length, 2);
    PutLE(out, offset + length == blob.size() ? kChunkFlagLast : 0, 2);
    Crc32 crc;
    crc.Update(Span<const uint8_t>(out.data() + at, kChunkCrcAt));
    crc.Update(Span<const uint8_t>(blob.data() + offset, length));
    PutLE(out, crc.Value(), 4);
    out.insert(out.end(), blob.begin() + static_cast<std::ptrdiff_t>(offset),
               blob.begin() + static_cast<std::ptrdiff_t>(offset + length));
  }
  return out;
}

}  // namespace glidepath::host
