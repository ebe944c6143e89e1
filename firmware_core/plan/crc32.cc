// CRC-32 by nibbles: two table lookups per byte against a 16-entry table.
#include "glidepath/plan/crc32.h"

namespace glidepath {

namespace {
// kNibbleTable[n] is the CRC register after shifting the 4-bit value n through the reflected
// polynomial 0xEDB88320 four times.
constexpr uint32_t kNibbleTable[16] = {
    0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
    0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
    0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu,
};
}  // namespace

void Crc32::Update(uint8_t byte) {
  uint32_t crc = state_ ^ byte;
  crc = (crc >> 4) ^ kNibbleTable[crc & 0xFu];
  crc = (crc >> 4) ^ kNibbleTable[crc & 0xFu];
  state_ = crc;
}

void Crc32::Update(Span<const uint8_t> bytes) {
  for (const uint8_t byte : bytes) Update(byte);
}

uint32_t Crc32::Of(Span<const uint8_t> bytes) {
  Crc32 crc;
  crc.Update(bytes);
  return crc.Value();
}

}  // namespace glidepath
