// Fixed<Rep, FracBits, Unit>: a fixed-point number whose format and unit are part of its type.
#pragma once

#include <stdint.h>

#include "glidepath/base/result.h"
#include "glidepath/base/wide.h"

namespace glidepath {

// Units carried in types, so that a position cannot be passed where a velocity is expected.
namespace units {
struct Counts {};         // encoder or step counts
struct CountsPerTick {};  // counts per tick of the interpolator clock
struct CountsPerTickSquared {};  // counts per tick per tick (acceleration limits)
struct Unitless {};       // normalized quantities: curve parameter u, arc-length fraction, time fraction
struct CountsPerParam {}; // counts per unit of a normalized parameter: dC/du of a curve piece
}  // namespace units

// A fixed-point value raw / 2^FracBits in Unit. Rep is int32_t or int64_t. Conversions that can
// lose range are checked and return Result; conversions that lose precision round by the
// project's one rule (to nearest, ties away from zero).
template <typename Rep, int FracBits, typename Unit>
class Fixed {
  static_assert(sizeof(Rep) == 4 || sizeof(Rep) == 8, "Rep must be int32_t or int64_t");
  static_assert(static_cast<Rep>(-1) < 0, "Rep must be signed");
  static_assert(FracBits >= 0 && FracBits < static_cast<int>(8 * sizeof(Rep)), "bad FracBits");

 public:
  using rep = Rep;
  using unit = Unit;
  static constexpr int kFracBits = FracBits;
  static constexpr int kIntBits = static_cast<int>(8 * sizeof(Rep)) - FracBits;

  constexpr Fixed() = default;
  static constexpr Fixed FromRaw(Rep raw) { return Fixed(raw); }
  constexpr Rep raw() const { return raw_; }

  // The integer v in this format; kOverflow when it does not fit.
  static constexpr Result<Fixed> FromInteger(int64_t v) {
    const Int128 wide = ShiftLeft(Int128::FromInt64(v), FracBits);
    if (!FitsRep(wide)) return Status::Overflow();
    return Fixed(static_cast<Rep>(wide.ToInt64Unchecked()));
  }

  // The nearest integer (ties away from zero).
  constexpr int64_t RoundToInteger() const { return RoundShift(static_cast<int64_t>(raw_), FracBits); }

  // This value in another format of the same unit; rounds when bits are dropped, and returns
  // kOverflow when the value does not fit the target.
  template <typename ToRep, int ToFrac>
  constexpr Result<Fixed<ToRep, ToFrac, Unit>> Convert() const {
    using To = Fixed<ToRep, ToFrac, Unit>;
    Int128 wide = Int128::FromInt64(static_cast<int64_t>(raw_));
    wide = ToFrac >= FracBits ? ShiftLeft(wide, ToFrac - FracBits)
                              : ShiftRightRound(wide, FracBits - ToFrac);
    if (!To::FitsRep(wide)) return Status::Overflow();
    return To::FromRaw(static_cast<ToRep>(wide.ToInt64Unchecked()));
  }

  // Checked sum and difference of two values of the same type.
  constexpr Result<Fixed> CheckedAdd(Fixed other) const {
    Rep out = 0;
    if (__builtin_add_overflow(raw_, other.raw_, &out)) return Status::Overflow();
    return Fixed(out);
  }
  constexpr Result<Fixed> CheckedSub(Fixed other) const {
    Rep out = 0;
    if (__builtin_sub_overflow(raw_, other.raw_, &out)) return Status::Overflow();
    return Fixed(out);
  }

  static constexpr bool FitsRep(Int128 v) {
    if (!v.FitsInt64()) return false;
    const int64_t x = v.ToInt64Unchecked();
    if (sizeof(Rep) == 8) return true;
    return x >= INT32_MIN && x <= INT32_MAX;
  }

  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Fixed a, Fixed b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Fixed a, Fixed b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator>(Fixed a, Fixed b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) { return a.raw_ >= b.raw_; }

 private:
  constexpr explicit Fixed(Rep raw) : raw_(raw) {}
  Rep raw_ = 0;
};

// The formats the pipeline shares. Positions and velocities keep 32 fraction bits, so a whole
// int32 count range and sub-micro-count resolution fit one int64.
using PositionQ32_32 = Fixed<int64_t, 32, units::Counts>;
using VelocityQ32_32 = Fixed<int64_t, 32, units::CountsPerTick>;
// The velocity feed-forward handed to drives: counts per tick with 16 fraction bits.
using VelocityQ16_16 = Fixed<int32_t, 16, units::CountsPerTick>;
// Accelerations (limits for controlled stops): counts per tick squared.
using AccelQ32_32 = Fixed<int64_t, 32, units::CountsPerTickSquared>;
// Normalized values in [0, 1] with 1.0 exactly representable (Q2.30 leaves room for 1 and a sign).
// This is the format in which stages hand normalized time tau, arc-length fraction s and the
// curve parameter u to each other.
using UnitQ2_30 = Fixed<int32_t, 30, units::Unitless>;
// Derivatives of normalized quantities (ds/dtau, du/ds), which may exceed 1.
using RateQ32_32 = Fixed<int64_t, 32, units::Unitless>;
// Curve coefficients (power basis, counts) and dC/du (counts per unit u): 24 fraction bits leave
// 39 integer bits, room for Bezier power-basis coefficients (up to 8x the control points'
// magnitude) over the whole int32 count range; see glidepath/curve/curve_pods.h.
using CurveCoeffQ40_24 = Fixed<int64_t, 24, units::Counts>;
using CurveSlopeQ40_24 = Fixed<int64_t, 24, units::CountsPerParam>;

}  // namespace glidepath
