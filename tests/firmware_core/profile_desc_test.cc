// ProfileDesc::Validate: hand-built descriptors accepted, and each broken invariant refused.
#include "glidepath/profile/profile_desc.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace glidepath {
namespace {

constexpr int64_t kOne = int64_t{1} << 40;

ProfilePiece Cubic(int32_t tau_start, int32_t width, int64_t c0, int64_t c1, int64_t c2,
                   int64_t c3) {
  ProfilePiece p{};
  p.tau_start = tau_start;
  p.shape = static_cast<uint8_t>(PieceShape::kCubic);
  p.inv_width = static_cast<int64_t>(((uint64_t{1} << 62) + static_cast<uint64_t>(width) / 2) /
                                     static_cast<uint64_t>(width));
  p.coeff[0] = c0;
  p.coeff[1] = c1;
  p.coeff[2] = c2;
  p.coeff[3] = c3;
  return p;
}

ProfileDesc Constant() {
  ProfileDesc d{};
  d.type = static_cast<uint8_t>(ProfileType::kConstant);
  d.piece_count = 1;
  d.pieces[0] = Cubic(0, 1 << 30, 0, kOne, 0, 0);
  return d;
}

// accel with t1 = 1/4, t2 = 3/4: v0 = 4/3; s = 8/3 tau^2, then linear, then the mirror image.
ProfileDesc Accel() {
  ProfileDesc d{};
  d.type = static_cast<uint8_t>(ProfileType::kAccel);
  d.piece_count = 3;
  const int32_t q = 1 << 28;
  const int64_t s1 = kOne / 6;                               // s(1/4) = v0 t1 / 2 = 1/6
  d.pieces[0] = Cubic(0, q, 0, 0, s1, 0);                    // s1 x^2
  d.pieces[1] = Cubic(q, 2 * q, s1, kOne - 2 * s1, 0, 0);    // linear to 5/6
  d.pieces[2] = Cubic(3 * q, q, kOne - s1, 2 * s1, -s1, 0);  // 5/6 + 2 s1 x - s1 x^2
  return d;
}

TEST(ProfileDesc, AcceptsWellFormedDescriptors) {
  EXPECT_EQ(Constant().Validate(), Status::Ok());
  EXPECT_EQ(Accel().Validate(), Status::Ok());
}

TEST(ProfileDesc, NamesTypes) {
  EXPECT_STREQ(ProfileTypeName(ProfileType::kScurve), "scurve");
  EXPECT_STREQ(ProfileTypeName(ProfileType::kEase), "ease");
  EXPECT_EQ(ProfileTypeName(static_cast<ProfileType>(0)), nullptr);
}

TEST(ProfileDesc, RefusesEachBrokenInvariant) {
  using Mutation = void (*)(ProfileDesc&);
  const Mutation mutations[] = {
      [](ProfileDesc& d) { d.type = 0; },
      [](ProfileDesc& d) { d.type = 7; },
      [](ProfileDesc& d) { d.reserved = 1; },
      [](ProfileDesc& d) { d.reserved2 = 1; },
      [](ProfileDesc& d) { d.piece_count = 0; },
      [](ProfileDesc& d) { d.piece_count = kMaxProfilePieces + 1; },
      [](ProfileDesc& d) { d.piece_count = 4; },  // more than accel's 3 (the 4th is zeroed)
      [](ProfileDesc& d) { d.type = static_cast<uint8_t>(ProfileType::kConstant); },  // 3 > 1
      [](ProfileDesc& d) { d.pieces[0].tau_start = 1; },
      [](ProfileDesc& d) { d.pieces[1].tau_start = d.pieces[2].tau_start; },
      [](ProfileDesc& d) { d.pieces[2].tau_start = 1 << 30; },
      [](ProfileDesc& d) { d.pieces[1].shape = 0; },
      [](ProfileDesc& d) { d.pieces[1].shape = static_cast<uint8_t>(PieceShape::kSineFall); },
      [](ProfileDesc& d) { d.pieces[1].reserved[2] = 9; },
      [](ProfileDesc& d) { d.pieces[1].inv_width += 2; },
      [](ProfileDesc& d) { d.pieces[1].inv_width = -d.pieces[1].inv_width; },
      [](ProfileDesc& d) { d.pieces[0].coeff[0] = 1; },                 // s(0) != 0
      [](ProfileDesc& d) { d.pieces[2].coeff[3] = 1; },                 // s(1) != 1
      [](ProfileDesc& d) { d.pieces[1].coeff[1] -= 1; },                // a gap between pieces
      [](ProfileDesc& d) { d.pieces[1].coeff[3] = int64_t{1} << 45; },  // coefficient too large
      // Piece 1 bends backwards: same ends, but slope -0.1 at its start.
      [](ProfileDesc& d) {
        d.pieces[1].coeff[1] = -kOne / 10;
        d.pieces[1].coeff[2] = kOne - 2 * (kOne / 6) + kOne / 10;
      },
      // Piece 1 with an interior dip: slope 1 x (x - 1/2)^2 shape shifted below zero.
      [](ProfileDesc& d) {
        const int64_t delta = kOne - 2 * (kOne / 6);  // its rise
        d.pieces[1].coeff[1] = delta;
        d.pieces[1].coeff[2] = -3 * delta;
        d.pieces[1].coeff[3] = 3 * delta - delta;  // ends still match: c1 + c2 + c3 = delta
      },
  };
  int index = 0;
  for (const Mutation mutate : mutations) {
    SCOPED_TRACE(index++);
    ProfileDesc d = Accel();
    mutate(d);
    EXPECT_EQ(d.Validate(), Status::CorruptData());
  }
}

TEST(ProfileDesc, RefusesSlopesBeyondTheRateFormat) {
  // A step of 1 over a 4-ulp piece has ds/dtau = 2^28 (allowed); over 1 ulp 2^30 is refused.
  for (int32_t width : {4, 1}) {
    ProfileDesc d{};
    d.type = static_cast<uint8_t>(ProfileType::kTable);
    d.piece_count = 2;
    d.pieces[0] = Cubic(0, width, 0, kOne, 0, 0);
    d.pieces[1] = Cubic(width, (1 << 30) - width, kOne, 0, 0, 0);
    EXPECT_EQ(d.Validate(), width == 4 ? Status::Ok() : Status::CorruptData()) << width;
  }
}

}  // namespace
}  // namespace glidepath
