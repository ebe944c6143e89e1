// Evaluation of validated profiles: piece lookup, local coordinate by reciprocal, Horner in Q24.40.
#include "glidepath/profile/evaluate_profile.h"

#include "glidepath/base/assert.h"
#include "glidepath/base/wide.h"
#include "glidepath/profile/quarter_sine.h"
#include "mul_shift.h"

namespace glidepath {

int64_t profile_detail::MulShift(int64_t a, int64_t b, int shift) {
  return ShiftRightRound(MulS64(a, b), shift).ToInt64Unchecked();
}

namespace {

constexpr int32_t kTauOne = int32_t{1} << 30;
constexpr int64_t kOneQ32 = int64_t{1} << 32;
constexpr int64_t kOneQ40 = int64_t{1} << 40;
// pi / 2 in Q24.40.
constexpr int64_t kHalfPiQ40 = 1727108826179;

// Validation keeps every product's rounded result within int64.
using profile_detail::MulShift;

// The last piece starting at or before tau.
uint32_t FindPiece(ProfileView profile, int32_t tau) {
  uint32_t lo = 0, hi = profile.piece_count();  // tau_start(lo) <= tau < tau_start(hi)
  while (hi - lo > 1) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (profile.tau_start(mid) <= tau) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

struct Located {
  ProfilePiece piece;  // decoded (the view's pieces may be records in flash)
  int64_t x;           // local coordinate in [0, 1], Q32
};

Located Locate(ProfileView profile, UnitQ2_30 tau) {
  GLIDEPATH_ASSERT(profile.piece_count() > 0);
  GLIDEPATH_ASSERT(tau.raw() >= 0 && tau.raw() <= kTauOne);
  Located at;
  at.piece = profile.piece(FindPiece(profile, tau.raw()));
  const uint64_t offset = static_cast<uint64_t>(tau.raw() - at.piece.tau_start);
  // offset * (2^62 / width) / 2^30 = offset / width in Q32.
  at.x = ShiftRightRound(MulU64(offset, static_cast<uint64_t>(at.piece.inv_width)), 30)
             .ToInt64Unchecked();
  if (at.x > kOneQ32) at.x = kOneQ32;
  return at;
}

}  // namespace

ProfileSample EvaluateProfile(ProfileView profile, UnitQ2_30 tau) {
  const Located at = Locate(profile, tau);
  const int64_t* c = at.piece.coeff;
  const int64_t x = at.x;
  int64_t s = 0;      // Q24.40
  int64_t slope = 0;  // ds/dx, Q24.40
  switch (static_cast<PieceShape>(at.piece.shape)) {
    case PieceShape::kCubic: {
      // Horner's rule as loops, one multiplication site each: ((c3 x + c2) x + c1) x + c0 and
      // (3 c3 x + 2 c2) x + c1.
      s = c[3];
      slope = 3 * c[3];
      for (int i = 2; i >= 0; --i) s = MulShift(s, x, 32) + c[i];
      for (int i = 2; i >= 1; --i) slope = MulShift(slope, x, 32) + i * c[i];
      break;
    }
    case PieceShape::kSineRise:
    case PieceShape::kSineFall: {
      // A rise is 1 - cos with slope sin, a fall is sin with slope cos: one copy for both.
      const bool rise = at.piece.shape == static_cast<uint8_t>(PieceShape::kSineRise);
      const int64_t sine = QuarterSine(LocalQ32_32::FromRaw(x)).raw();
      const int64_t cosine = QuarterSine(LocalQ32_32::FromRaw(kOneQ32 - x)).raw();
      s = c[0] + MulShift(c[1], rise ? kOneQ40 - cosine : sine, 40);
      slope = MulShift(MulShift(c[1], kHalfPiQ40, 40), rise ? sine : cosine, 40);
      break;
    }
  }
  int64_t s30 = RoundShift(s, 10);
  if (s30 < 0) s30 = 0;
  if (s30 > kTauOne) s30 = kTauOne;
  // ds/dtau = slope / width; in raw units slope * inv_width / 2^40 (Q32).
  const int64_t rate = slope <= 0 ? 0 : MulShift(slope, at.piece.inv_width, 40);
  ProfileSample out;
  out.s = UnitQ2_30::FromRaw(static_cast<int32_t>(s30));
  out.ds_dtau = RateQ32_32::FromRaw(rate);
  return out;
}

Result<RateQ32_32> EvaluateProfileCurvature(ProfileView profile, UnitQ2_30 tau) {
  const Located at = Locate(profile, tau);
  const int64_t* c = at.piece.coeff;
  int64_t bend = 0;  // d2s/dx2, Q24.40
  switch (static_cast<PieceShape>(at.piece.shape)) {
    case PieceShape::kCubic:
      bend = MulShift(6 * c[3], at.x, 32) + 2 * c[2];
      break;
    case PieceShape::kSineRise:
    case PieceShape::kSineFall: {
      const bool rise = at.piece.shape == static_cast<uint8_t>(PieceShape::kSineRise);
      const int64_t wave = QuarterSine(LocalQ32_32::FromRaw(rise ? kOneQ32 - at.x : at.x)).raw();
      const int64_t scale = MulShift(MulShift(c[1], kHalfPiQ40, 40), kHalfPiQ40, 40);
      bend = rise ? MulShift(scale, wave, 40) : -MulShift(scale, wave, 40);
      break;
    }
  }
  // d2s/dtau2 = bend / width^2; in raw units bend * inv_width^2 / 2^72 (Q32), in two checked steps.
  const Int128 per_width = ShiftRightRound(MulS64(bend, at.piece.inv_width), 40);
  if (!per_width.FitsInt64()) return Status::Overflow();
  const Int128 value =
      ShiftRightRound(MulS64(per_width.ToInt64Unchecked(), at.piece.inv_width), 32);
  if (!value.FitsInt64()) return Status::Overflow();
  return RateQ32_32::FromRaw(value.ToInt64Unchecked());
}

}  // namespace glidepath
