// ByteReader's signed reads and moves: two's complement from the unsigned bytes, no UB.
#include "glidepath/base/byte_reader.h"

namespace glidepath {

Status ByteReader::ReadLittleEndian(size_t width, uint64_t* out) {
  if (remaining() < width) return Status::CorruptData();
  uint64_t value = 0;
  for (size_t i = 0; i < width; ++i) value |= uint64_t{bytes_[position_ + i]} << (8 * i);
  position_ += width;
  *out = value;
  return Status::Ok();
}

// Each narrow read takes the low bytes of the shared loop's value, which has exactly `width`.
Status ByteReader::ReadU8(uint8_t* out) {
  uint64_t value = 0;
  GLIDEPATH_TRY(ReadLittleEndian(1, &value));
  *out = static_cast<uint8_t>(value);
  return Status::Ok();
}

Status ByteReader::ReadU16(uint16_t* out) {
  uint64_t value = 0;
  GLIDEPATH_TRY(ReadLittleEndian(2, &value));
  *out = static_cast<uint16_t>(value);
  return Status::Ok();
}

Status ByteReader::ReadU32(uint32_t* out) {
  uint64_t value = 0;
  GLIDEPATH_TRY(ReadLittleEndian(4, &value));
  *out = static_cast<uint32_t>(value);
  return Status::Ok();
}

Status ByteReader::ReadU64(uint64_t* out) { return ReadLittleEndian(8, out); }

Status ByteReader::ReadI32(int32_t* out) {
  uint32_t raw = 0;
  GLIDEPATH_TRY(ReadU32(&raw));
  // Two's complement by arithmetic, not by a cast of an out-of-range value.
  *out = raw <= 0x7FFFFFFFu ? static_cast<int32_t>(raw)
                            : static_cast<int32_t>(raw - 0x80000000u) + INT32_MIN;
  return Status::Ok();
}

Status ByteReader::ReadI64(int64_t* out) {
  uint64_t raw = 0;
  GLIDEPATH_TRY(ReadU64(&raw));
  *out = raw <= 0x7FFFFFFFFFFFFFFFull
             ? static_cast<int64_t>(raw)
             : static_cast<int64_t>(raw - 0x8000000000000000ull) + INT64_MIN;
  return Status::Ok();
}

Status ByteReader::Skip(size_t count) {
  if (remaining() < count) return Status::CorruptData();
  position_ += count;
  return Status::Ok();
}

Status ByteReader::Seek(size_t offset) {
  if (offset > bytes_.size()) return Status::CorruptData();
  position_ = offset;
  return Status::Ok();
}

}  // namespace glidepath
