// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320): the checksum that closes a plan blob.
#pragma once

#include <stdint.h>

#include "glidepath/base/span.h"

namespace glidepath {

// The CRC-32 of any message followed by its own CRC (little-endian): a plan's CRC is checked as
// its bytes go by, without holding the bytes it covers.
constexpr uint32_t kCrc32Residue = 0x2144DF1Cu;

// The running state of a CRC-32. Feed bytes in any number of pieces; Value() gives the CRC of
// everything fed so far. Uses a 16-entry nibble table (64 bytes of flash) instead of the usual
// 1 KiB byte table: a plan is checked once at load, so speed matters less than size.
class Crc32 {
 public:
  void Update(Span<const uint8_t> bytes);
  void Update(uint8_t byte);
  uint32_t Value() const { return ~state_; }

  // The CRC-32 of `bytes` in one call.
  static uint32_t Of(Span<const uint8_t> bytes);

 private:
  uint32_t state_ = 0xFFFFFFFFu;
};

}  // namespace glidepath
