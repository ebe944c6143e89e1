// The synthetic stream program (toolchain/baremetal/stream_program.h) on the host: it must give
// the hash the Cortex-M images check against, here and on aarch64.
#include "stream_program.h"

#include <gtest/gtest.h>

#include <memory>

namespace glidepath::baremetal {
namespace {

uint64_t ExpectedTicks() {
  uint64_t ticks = 0;
  for (uint32_t k = 0; k < kStreamSegments; ++k) ticks += StreamSegmentTicks(k);
  return ticks;
}

TEST(StreamProgram, GivesTheHashEveryMachineMustGive) {
  auto interpolator = std::make_unique<StreamInterpolator>();
  StreamHash hash;
  uint64_t ticks = 0;
  ASSERT_TRUE(RunStreamInline(*interpolator, &hash, &ticks).ok());
  EXPECT_EQ(ticks, ExpectedTicks());
  EXPECT_EQ(interpolator->underrun_events(), 0u);
  EXPECT_EQ(hash.value(), kStreamGoldenHash) << "stream_fnv1a64 0x" << std::hex << hash.value();
}

TEST(StreamProgram, HashSeesEveryByte) {
  // One count on one axis of one tick changes the hash.
  AxisSetpoint a[2] = {{5, VelocityQ16_16::FromRaw(7)}, {-3, VelocityQ16_16::FromRaw(0)}};
  AxisSetpoint b[2] = {{5, VelocityQ16_16::FromRaw(7)}, {-2, VelocityQ16_16::FromRaw(0)}};
  StreamHash ha, hb;
  ha.Add(a);
  hb.Add(b);
  EXPECT_NE(ha.value(), hb.value());
  // FNV-1a 64 of the empty input is the offset basis.
  EXPECT_EQ(StreamHash().value(), 0xcbf29ce484222325ull);
}

}  // namespace
}  // namespace glidepath::baremetal
