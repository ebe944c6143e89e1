// ByteReader: bounds-checked little-endian reads from a byte span that may sit in flash.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"

namespace glidepath {

// Reads fixed-width little-endian integers one byte at a time, so that the blob needs no
// alignment and no type punning. Every read checks the remaining length first; a failed read
// leaves the position unchanged and the output untouched.
class ByteReader {
 public:
  constexpr ByteReader() = default;
  constexpr explicit ByteReader(Span<const uint8_t> bytes) : bytes_(bytes) {}

  constexpr size_t position() const { return position_; }
  constexpr size_t remaining() const { return bytes_.size() - position_; }

  // Each Read returns: kOk; kCorruptData when fewer bytes remain than the value needs.
  Status ReadU8(uint8_t* out);
  Status ReadU16(uint16_t* out);
  Status ReadU32(uint32_t* out);
  Status ReadU64(uint64_t* out);
  Status ReadI32(int32_t* out);
  Status ReadI64(int64_t* out);

  // Moves past `count` bytes. Returns: kOk; kCorruptData when fewer remain.
  Status Skip(size_t count);
  // Jumps to an absolute offset. Returns: kOk; kCorruptData when it lies past the end.
  Status Seek(size_t offset);

 private:
  // The one little-endian loop every read shares (out of line: the plan reader calls the reads
  // from some forty places, and each inlined copy of the loop cost flash).
  Status ReadLittleEndian(size_t width, uint64_t* out);

  Span<const uint8_t> bytes_;
  size_t position_ = 0;
};

// Little-endian loads at any alignment from bytes whose bounds the caller has checked (a record
// that a view validated when it was created): no length check, no type punning.
inline uint16_t LoadU16LE(const uint8_t* p) { return static_cast<uint16_t>(p[0] | p[1] << 8); }
inline uint32_t LoadU32LE(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
inline int32_t LoadI32LE(const uint8_t* p) { return static_cast<int32_t>(LoadU32LE(p)); }
inline uint64_t LoadU64LE(const uint8_t* p) {
  return uint64_t{LoadU32LE(p)} | uint64_t{LoadU32LE(p + 4)} << 32;
}
inline int64_t LoadI64LE(const uint8_t* p) { return static_cast<int64_t>(LoadU64LE(p)); }

}  // namespace glidepath
