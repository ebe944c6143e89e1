// ByteReader's signed reads and moves: two's complement from the unsigned bytes, no UB.
#include "glidepath/base/byte_reader.h"

namespace glidepath {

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
  *out = raw <= 0x7FFFFFFFFFFFFFFFull ? static_cast<int64_t>(raw)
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
