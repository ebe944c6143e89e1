// plan/: CRC-32 against the standard check value, ByteReader's little-endian reads and bounds.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "glidepath/base/byte_reader.h"
#include "glidepath/plan/crc32.h"

namespace glidepath {
namespace {

TEST(Crc32, MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  const Span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(text), std::strlen(text));
  EXPECT_EQ(Crc32::Of(bytes), 0xCBF43926u);
  EXPECT_EQ(Crc32::Of(Span<const uint8_t>()), 0u);
}

TEST(Crc32, PiecewiseEqualsWhole) {
  uint8_t data[300];
  for (int i = 0; i < 300; ++i) data[i] = static_cast<uint8_t>(i * 37 + 11);
  Crc32 crc;
  crc.Update(Span<const uint8_t>(data, 100));
  crc.Update(data[100]);
  crc.Update(Span<const uint8_t>(data + 101, 199));
  EXPECT_EQ(crc.Value(), Crc32::Of(Span<const uint8_t>(data, 300)));
  data[150] ^= 0x10;  // one flipped bit changes the checksum
  EXPECT_NE(crc.Value(), Crc32::Of(Span<const uint8_t>(data, 300)));
}

TEST(ByteReader, ReadsLittleEndianAtAnyAlignment) {
  const uint8_t data[] = {0xAA, 0x01, 0x02, 0x03, 0x04, 0xFE, 0xFF, 0xFF, 0xFF,
                          0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80};
  ByteReader reader{Span<const uint8_t>(data)};
  uint8_t u8 = 0;
  ASSERT_TRUE(reader.ReadU8(&u8).ok());
  EXPECT_EQ(u8, 0xAA);
  uint32_t u32 = 0;
  ASSERT_TRUE(reader.ReadU32(&u32).ok());  // starts at an odd offset
  EXPECT_EQ(u32, 0x04030201u);
  int32_t i32 = 0;
  ASSERT_TRUE(reader.ReadI32(&i32).ok());
  EXPECT_EQ(i32, -2);
  int64_t i64 = 0;
  ASSERT_TRUE(reader.ReadI64(&i64).ok());
  EXPECT_EQ(i64, INT64_MIN);
  EXPECT_EQ(reader.remaining(), 0u);
}

TEST(ByteReader, RefusesToReadPastTheEnd) {
  const uint8_t data[] = {1, 2, 3};
  ByteReader reader{Span<const uint8_t>(data)};
  uint32_t value = 77;
  EXPECT_EQ(reader.ReadU32(&value), Status::CorruptData());
  EXPECT_EQ(value, 77u);
  EXPECT_EQ(reader.position(), 0u);
  uint16_t u16 = 0;
  ASSERT_TRUE(reader.ReadU16(&u16).ok());
  EXPECT_EQ(u16, 0x0201);
  EXPECT_EQ(reader.Skip(2), Status::CorruptData());
  EXPECT_EQ(reader.Seek(4), Status::CorruptData());
  ASSERT_TRUE(reader.Seek(3).ok());
  uint8_t u8 = 0;
  EXPECT_EQ(reader.ReadU8(&u8), Status::CorruptData());
}

}  // namespace
}  // namespace glidepath
