// Plan chunks: plan.bin cut into the checked chunks a firmware reads from a link (plan_source.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace glidepath::host {

// The default payload per chunk: small against a 1 KiB firmware buffer, 6 % framing overhead.
inline constexpr size_t kDefaultChunkPayload = 256;

// `blob` (any bytes; `glidepath chunk` validates the plan first) as a stream of chunks of
// `payload_bytes` (1 .. 65535) each, the last one shorter, framed as firmware_core's
// plan_source.h says: magic, plan offset, length, flags (last), CRC-32 of header and payload.
std::vector<uint8_t> ChunkPlan(const std::vector<uint8_t>& blob,
                               size_t payload_bytes = kDefaultChunkPayload);

}  // namespace glidepath::host
