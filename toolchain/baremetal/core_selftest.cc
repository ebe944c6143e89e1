// A bare-metal program that runs firmware_core's public API on the target and reports over
// semihosting: proof that the core links without heap, exceptions or floating point, and that
// its integer arithmetic gives the same answers on Cortex-M as on the host.
#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/base/result.h"
#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/base/wide.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/devices/setpoint_sink.h"
#include "glidepath/interpolator/interpolator.h"
#include "glidepath/segment/axis_cubic.h"
#include "glidepath/segment/segment.h"
#include "semihosting.h"

namespace {

using glidepath::baremetal::Write;
using glidepath::baremetal::WriteInt;

int g_checks = 0;
int g_failures = 0;

void Check(const char* name, int64_t got, int64_t want) {
  ++g_checks;
  if (got == want) return;
  ++g_failures;
  Write("FAIL ");
  Write(name);
  Write(": got ");
  WriteInt(got);
  Write(", want ");
  WriteInt(want);
  Write("\n");
}

// Inputs read through volatile so that the compiler cannot fold the arithmetic at build time:
// the target's instructions must compute every answer.
volatile int64_t g_max = INT64_MAX;
volatile int64_t g_min = INT64_MIN;
volatile int64_t g_a = 0x0123456789abcdef;
volatile int64_t g_b = 0x0fedcba987654321;
volatile int64_t g_three = 3;
volatile int64_t g_half_q32 = int64_t{1} << 31;

void CheckWideArithmetic() {
  using namespace glidepath;
  const Int128 square = MulS64(g_max, g_max);  // (2^63 - 1)^2 = 2^126 - 2^64 + 1
  Check("MulS64 max*max hi", square.hi, 0x3fffffffffffffff);
  Check("MulS64 max*max lo", static_cast<int64_t>(square.lo), 1);
  const Int128 mixed = MulS64(g_min, g_max);  // -2^63 (2^63 - 1)
  Check("MulS64 min*max hi", mixed.hi, static_cast<int64_t>(0xc000000000000000u));
  Check("MulS64 min*max lo", static_cast<int64_t>(mixed.lo), static_cast<int64_t>(0x8000000000000000u));

  const Result<int64_t> product = MulShiftRound(g_a, g_b, 60);
  Check("MulShiftRound a*b>>60", product.value_or(0), 0x121fa00ad77d742);
  const Result<int64_t> negative = MulShiftRound(-g_a, g_b, 60);
  Check("MulShiftRound -a*b>>60", negative.value_or(0), -0x121fa00ad77d742);
  // Ties round away from zero: 3 * 0.5 = 1.5 -> 2, and -1.5 -> -2.
  Check("MulShiftRound tie +", MulShiftRound(g_three, g_half_q32, 32).value_or(0), 2);
  Check("MulShiftRound tie -", MulShiftRound(-g_three, g_half_q32, 32).value_or(0), -2);
  Check("MulShiftRound overflow", static_cast<int64_t>(MulShiftRound(g_max, g_max, 1).status().code()),
        static_cast<int64_t>(StatusCode::kOverflow));

  Check("RoundShift -5>>1", RoundShift(-5 * g_three / 3, 1), -3);
  Check("RoundShift 5>>1", RoundShift(5 * g_three / 3, 1), 3);
  const Int128 rounded = ShiftRightRound(MulS64(g_max, g_max), 64);
  Check("ShiftRightRound 128>>64", rounded.ToInt64Unchecked(), 0x3fffffffffffffff);
  Check("CheckedAdd overflow", static_cast<int64_t>(CheckedAdd(g_max, 1).status().code()),
        static_cast<int64_t>(StatusCode::kOverflow));
  Check("CheckedAdd", CheckedAdd(g_max, -g_three).value_or(0), INT64_MAX - 3);
}

void CheckFixedPoint() {
  using namespace glidepath;
  const PositionQ32_32 one_and_half = PositionQ32_32::FromRaw(3 * g_half_q32);  // 1.5 counts
  Check("Fixed RoundToInteger 1.5", one_and_half.RoundToInteger(), 2);
  Check("Fixed RoundToInteger -1.5", PositionQ32_32::FromRaw(-3 * g_half_q32).RoundToInteger(), -2);
  const auto q16 = one_and_half.Convert<int32_t, 16>();
  Check("Fixed Convert Q32.32->Q16.16", q16.ok() ? q16->raw() : 0, 0x18000);
  Check("Fixed FromInteger fits", PositionQ32_32::FromInteger(INT32_MAX).value_or({}).raw(),
        int64_t{INT32_MAX} << 32);
  Check("Fixed FromInteger overflow",
        static_cast<int64_t>(PositionQ32_32::FromInteger(g_max / g_max << 31).status().code()),
        static_cast<int64_t>(StatusCode::kOverflow));
  const VelocityQ32_32 fast = VelocityQ32_32::FromRaw(g_max);
  Check("Fixed Convert overflow", static_cast<int64_t>(fast.Convert<int32_t, 16>().status().code()),
        static_cast<int64_t>(StatusCode::kOverflow));
  const auto sum = one_and_half.CheckedAdd(one_and_half);
  Check("Fixed CheckedAdd", sum.ok() ? sum->raw() : 0, int64_t{3} << 32);
}

// A sink that folds every setpoint into a checksum, called through the core's interface.
class ChecksumSink final : public glidepath::SetpointSink {
 public:
  glidepath::Status Write(uint64_t tick, glidepath::Span<const glidepath::AxisSetpoint> axes) override {
    if (axes.size() != 2) return glidepath::Status::InvalidArgument();
    for (const glidepath::AxisSetpoint& axis : axes) {
      sum_ = sum_ * 31 + static_cast<int64_t>(tick) + axis.position + axis.velocity.raw();
    }
    return glidepath::Status::Ok();
  }
  int64_t sum() const { return sum_; }

 private:
  int64_t sum_ = 0;
};

void CheckDevices() {
  using namespace glidepath;
  ChecksumSink sink;
  SetpointSink& device = sink;
  AxisSetpoint axes[2] = {{static_cast<int32_t>(g_three), VelocityQ16_16::FromRaw(1 << 16)},
                          {-7, VelocityQ16_16::FromRaw(-2)}};
  Check("SetpointSink Write", static_cast<int64_t>(device.Write(5, axes).code()),
        static_cast<int64_t>(StatusCode::kOk));
  Check("SetpointSink wrong axes", static_cast<int64_t>(device.Write(6, Span<const AxisSetpoint>(axes, 1)).code()),
        static_cast<int64_t>(StatusCode::kInvalidArgument));
  // ((0*31 + 5 + 3 + 65536) * 31) + 5 - 7 - 2
  Check("SetpointSink checksum", sink.sum(), (5 + 3 + 65536) * 31 + 5 - 7 - 2);
}

// One tick of the interpolator from `start` with step `step` (raw Q32.32): the position and the
// feed-forward its inner loop writes (on ARMv7-M the rounding is the loop's own carry-flag code),
// each rounded to nearest with ties away from zero.
glidepath::AxisSetpoint OneTick(int64_t start, int64_t step) {
  using namespace glidepath;
  static Interpolator<1, 4> interpolator;
  const PositionQ32_32 from = PositionQ32_32::FromRaw(start);
  AxisSetpoint out[1];
  Segment<1> segment;
  segment.ticks = 1;
  segment.axis_count = 1;
  const Result<AxisCubic> axis = AxisCubic::FromDifferences(from, step, 0, 0, 1);
  if (!interpolator.Reset(Span<const PositionQ32_32>(&from, 1)).ok() || !axis.ok()) return out[0];
  segment.axes[0] = *axis;
  if (!interpolator.TryPush(segment).ok()) return out[0];
  interpolator.Tick(Span<AxisSetpoint>(out, 1));
  return out[0];
}

void CheckInterpolatorRounding() {
  // 0.5 count; a step of half >> 16 = 2^15 raw is 0.5 of the feed-forward's unit.
  const int64_t half = g_half_q32;
  Check("Tick position -0.5", OneTick(-half, 0).position, -1);
  Check("Tick position 0.5", OneTick(half - 1, 1).position, 1);
  Check("Tick position -1.5", OneTick(-3 * half, 0).position, -2);
  Check("Tick position -0.5 + 1 raw", OneTick(-half + 1, 0).position, 0);
  Check("Tick position -1 raw", OneTick(0, -1).position, 0);
  Check("Tick position 2.5", OneTick(4 * half, half).position, 3);
  Check("Tick feed-forward 0.5", OneTick(0, half >> 16).velocity.raw(), 1);
  Check("Tick feed-forward -0.5", OneTick(0, -(half >> 16)).velocity.raw(), -1);
  Check("Tick feed-forward below 0.5", OneTick(0, (half >> 16) - 1).velocity.raw(), 0);
  Check("Tick feed-forward above -0.5", OneTick(0, 1 - (half >> 16)).velocity.raw(), 0);
  Check("Tick feed-forward -1.5", OneTick(0, -3 * (half >> 16)).velocity.raw(), -2);
  Check("Tick feed-forward 40000.5", OneTick(0, 80001 * (half >> 16)).velocity.raw(),
        80001 / 2 + 1);
}

}  // namespace

int main() {
  CheckWideArithmetic();
  CheckFixedPoint();
  CheckDevices();
  CheckInterpolatorRounding();
  Write("core selftest: ");
  WriteInt(g_failures == 0 ? g_checks : g_checks - g_failures);
  Write(" of ");
  WriteInt(g_checks);
  Write(g_failures == 0 ? " checks passed, all ok\n" : " checks passed, FAILED\n");
  return g_failures == 0 ? 0 : 1;
}
