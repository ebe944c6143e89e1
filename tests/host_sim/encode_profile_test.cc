// EncodeProfile: the descriptor's structure, fixed-point monotonicity, and corruption refused.
#include "glidepath/host/profiles/encode_profile.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "glidepath/host/profiles/profile.h"
#include "glidepath/profile/evaluate_profile.h"

namespace glidepath::host {
namespace {

constexpr int32_t kTauOne = int32_t{1} << 30;

std::vector<Profile> OneOfEach() {
  return {Profile::Constant(1),
          Profile::Ease(0.2, 0.7, 1),
          Profile::Accel(0.1, 0.6, 1),
          Profile::Table({{0, 0}, {0.1, 0.05}, {0.3, 0.05}, {0.6, 0.7}, {1, 1}}, 1),
          Profile::Trapezoid(100, 20, 50),
          Profile::Scurve(20, 2, 1, 1)};
}

TEST(EncodeProfile, KeepsTypeAndPieces) {
  const ProfileDesc scurve = EncodeProfile(Profile::Scurve(20, 2, 1, 1));
  EXPECT_EQ(scurve.type, static_cast<uint8_t>(ProfileType::kScurve));
  EXPECT_EQ(scurve.piece_count, 7);
  const ProfileDesc ease = EncodeProfile(Profile::Ease(0.25, 0.75, 1));
  ASSERT_EQ(ease.piece_count, 3);
  EXPECT_EQ(ease.pieces[0].shape, static_cast<uint8_t>(PieceShape::kSineRise));
  EXPECT_EQ(ease.pieces[1].shape, static_cast<uint8_t>(PieceShape::kCubic));
  EXPECT_EQ(ease.pieces[2].shape, static_cast<uint8_t>(PieceShape::kSineFall));
  EXPECT_EQ(ease.pieces[1].tau_start, 1 << 28);
  EXPECT_EQ(EncodeProfile(Profile::Ease(0, 1, 1)).piece_count, 1);
  EXPECT_EQ(EncodeProfile(Profile::Trapezoid(0, 1, 1)).piece_count, 1);  // zero length
  // The largest table the parser admits fits.
  std::vector<TablePoint> points;
  for (size_t i = 0; i < kMaxTablePoints; ++i) {
    const double t = static_cast<double>(i) / (kMaxTablePoints - 1);
    points.push_back({t, t * t});
  }
  EXPECT_EQ(EncodeProfile(Profile::Table(points, 1)).piece_count, kMaxProfilePieces);
}

// A computed profile (what "optimal" gives) of far more pieces than a ProfileDesc holds: every
// piece encoded, the result validates and runs s = tau^2 to within 2^-24; only the
// fixed-capacity descriptor refuses it.
TEST(EncodeProfile, ComputedProfilesOfAnyPieceCountUpToThePlanFormats) {
  constexpr int kPieces = 1000;
  std::vector<ReferencePiece> pieces;
  for (int k = 0; k < kPieces; ++k) {
    ReferencePiece p;
    p.tau_begin = static_cast<double>(k) / kPieces;
    p.tau_end = k + 1 == kPieces ? 1.0 : static_cast<double>(k + 1) / kPieces;
    p.shape = ReferenceShape::kPolynomial;
    p.anchor = p.tau_begin;
    p.c[0] = p.tau_begin * p.tau_begin;
    p.c[1] = 2 * p.tau_begin;
    p.c[2] = 1;
    pieces.push_back(p);
  }
  const Profile profile = Profile::Computed(std::move(pieces), 1.0, 1.0);
  const EncodedProfile encoded = EncodeProfilePieces(profile);
  ASSERT_EQ(encoded.pieces.size(), static_cast<size_t>(kPieces));
  EXPECT_EQ(encoded.type, ProfileType::kTable);
  ASSERT_TRUE(ValidateProfile(encoded.view()).ok());
  for (int32_t raw = 0; raw <= kTauOne; raw += 1 << 14) {
    const double tau = raw / static_cast<double>(kTauOne);
    const double s = EvaluateProfile(encoded.view(), UnitQ2_30::FromRaw(raw)).s.raw() / static_cast<double>(kTauOne);
    ASSERT_NEAR(s, tau * tau, 1.0 / (1 << 24)) << "tau raw " << raw;
  }
  EXPECT_THROW(EncodeProfile(profile), std::logic_error);
  // What fits a descriptor encodes to the same pieces either way.
  const Profile scurve = Profile::Scurve(20, 2, 1, 1);
  const ProfileDesc desc = EncodeProfile(scurve);
  const EncodedProfile same = EncodeProfilePieces(scurve);
  ASSERT_EQ(same.pieces.size(), desc.piece_count);
  EXPECT_EQ(std::memcmp(same.pieces.data(), desc.pieces, same.pieces.size() * sizeof(ProfilePiece)), 0);
}

// The fixed-point s never decreases from one tau to the next, on a dense grid.
TEST(EncodeProfile, FixedPointIsMonotoneOnADenseGrid) {
  for (const Profile& p : OneOfEach()) {
    const ProfileDesc desc = EncodeProfile(p);
    int32_t prev = 0;
    for (int32_t raw = 0; raw <= kTauOne; raw += 1 << 11) {
      const int32_t s = EvaluateProfile(desc.view(), UnitQ2_30::FromRaw(raw)).s.raw();
      ASSERT_GE(s, prev) << ProfileTypeName(p.type()) << " tau raw " << raw;
      prev = s;
    }
    EXPECT_EQ(prev, kTauOne);
  }
}

// Every single-bit flip of a used piece's tau_start, reserved bytes, inv_width or coefficients
// is refused. A flipped shape byte may still describe a valid profile (a straight cubic read as
// a sine of the same ends); then evaluation must stay safe: monotone, from 0 to 1.
TEST(EncodeProfile, EverySingleBitCorruptionIsRefusedOrHarmless) {
  int refused = 0, harmless = 0;
  for (const Profile& p : OneOfEach()) {
    const ProfileDesc good = EncodeProfile(p);
    for (size_t piece = 0; piece < good.piece_count; ++piece) {
      for (size_t byte = 0; byte < sizeof(ProfilePiece); ++byte) {
        for (int bit = 0; bit < 8; ++bit) {
          ProfileDesc bad = good;
          reinterpret_cast<unsigned char*>(&bad.pieces[piece])[byte] ^=
              static_cast<unsigned char>(1u << bit);
          if (bad.Validate() != Status::Ok()) {
            ++refused;
            continue;
          }
          ASSERT_EQ(byte, offsetof(ProfilePiece, shape))
              << ProfileTypeName(p.type()) << " piece " << piece << " byte " << byte << " bit "
              << bit;
          ++harmless;
          int32_t prev = 0;
          for (int32_t raw = 0; raw <= kTauOne; raw += 1 << 16) {
            const int32_t s = EvaluateProfile(bad.view(), UnitQ2_30::FromRaw(raw)).s.raw();
            ASSERT_GE(s, prev);
            prev = s;
          }
          ASSERT_EQ(prev, kTauOne);
        }
      }
    }
  }
  EXPECT_GT(refused, 1000);
  std::printf("  single-bit flips: %d refused, %d harmless shape changes accepted\n", refused,
              harmless);
}

TEST(EncodeProfile, CorruptHeadersAreRefused) {
  const ProfileDesc good = EncodeProfile(Profile::Scurve(20, 2, 1, 1));
  ProfileDesc bad = good;
  bad.piece_count = 8;  // an scurve has at most 7 pieces
  EXPECT_EQ(bad.Validate(), Status::CorruptData());
  bad = good;
  bad.piece_count = 6;  // the last piece missing: s(1) != 1
  EXPECT_EQ(bad.Validate(), Status::CorruptData());
  bad = good;
  bad.type = static_cast<uint8_t>(ProfileType::kTrapezoid);  // 7 pieces > 3
  EXPECT_EQ(bad.Validate(), Status::CorruptData());
  bad = good;
  bad.piece_count = 0xffff;
  EXPECT_EQ(bad.Validate(), Status::CorruptData());
}

}  // namespace
}  // namespace glidepath::host
