// ProfileDesc: a distance-time profile s(tau) as the plan carries it, plain integers only.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/byte_reader.h"
#include "glidepath/base/fixed.h"
#include "glidepath/base/span.h"
#include "glidepath/base/status.h"

namespace glidepath {

// Coefficients of a piece and the sine kernel's output: Q24.40, so that a rounding step costs
// 2^-41 (far below the 2^-30 of UnitQ2_30) and the largest coefficient of a monotone piece (< 16)
// fits with room for Horner's intermediate sums.
using CoeffQ24_40 = Fixed<int64_t, 40, units::Unitless>;

// The profile the user asked for. Zero is not a type, so a zeroed descriptor never validates.
enum class ProfileType : uint8_t {
  kConstant = 1,
  kEase = 2,
  kAccel = 3,
  kTable = 4,
  kTrapezoid = 5,
  kScurve = 6,
};

// "constant", "ease", "accel", "table", "trapezoid", "scurve"; nullptr for anything else.
const char* ProfileTypeName(ProfileType type);

// How one piece maps its local coordinate x in [0, 1] to s. S(x) is sin(pi x / 2).
enum class PieceShape : uint8_t {
  kCubic = 1,     // s = c0 + c1 x + c2 x^2 + c3 x^3
  kSineRise = 2,  // s = c0 + c1 (1 - S(1 - x)) = c0 + c1 (1 - cos(pi x / 2)): ease's first
  kSineFall = 3,  // s = c0 + c1 S(x): ease's last piece
};

// One piece of s(tau). It starts at tau_start and ends where the next piece starts (the last one
// at tau = 1). The local coordinate is x = (tau - tau_start) * inv_width / 2^62 * 2^30 (an exact
// reciprocal product, so evaluation never divides). Every field is a fixed-width integer so that
// the plan loader can decode it field by field.
struct ProfilePiece {
  int32_t tau_start;    // UnitQ2_30 raw
  uint8_t shape;        // PieceShape
  uint8_t reserved[3];  // zero
  int64_t inv_width;  // round(2^62 / width_raw), width_raw = next tau_start - tau_start (Q2.30 raw)
  int64_t coeff[4];   // CoeffQ24_40 raw: c0..c3 above; sine pieces use c0 and c1 only
};
static_assert(sizeof(ProfilePiece) == 48, "ProfilePiece is part of the plan format");

// The most pieces one profile may have in a plan: the format's u16 count. A table profile of up
// to 65536 points; every other type has at most 7 pieces.
inline constexpr uint32_t kMaxPlanProfilePieces = 0xFFFF;

// What a ProfileDesc (a hand-built or host-encoded descriptor in RAM) can hold: a table profile
// of up to 65 points, and every other type with room to spare. 48 bytes each: 3 KiB per
// descriptor. A plan's profile is not bound by it: the runtime reads its pieces in place.
inline constexpr size_t kMaxProfilePieces = 64;

// A profile piece in the plan's byte form: 48 bytes, little-endian, no alignment (the layout of
// ProfilePiece field by field).
inline constexpr size_t kProfilePieceRecordBytes = 48;

// Decodes one piece record from its 48 bytes, whose bounds the caller has checked (a view's
// records), at any alignment.
ProfilePiece LoadProfilePieceRecord(const uint8_t* record);

// A profile without owning its pieces: what validation and evaluation take. The pieces are
// either decoded structs in RAM (ProfileDesc, a host encoder) or the plan's piece records where
// they lie (flash, any alignment), decoded one at a time when evaluation needs them, so that a
// profile of any length costs no RAM.
class ProfileView {
 public:
  constexpr ProfileView() = default;
  // Over decoded pieces.
  constexpr ProfileView(ProfileType type, Span<const ProfilePiece> pieces)
      : type_(type), pieces_(pieces.data()), count_(static_cast<uint32_t>(pieces.size())) {}
  // Over piece records: records.size() / 48 pieces (a remainder is ignored).
  static ProfileView OverRecords(ProfileType type, Span<const uint8_t> records) {
    ProfileView view;
    view.type_ = type;
    view.records_ = records;
    view.count_ = static_cast<uint32_t>(records.size() / kProfilePieceRecordBytes);
    return view;
  }

  ProfileType type() const { return type_; }
  uint32_t piece_count() const { return count_; }
  // Piece i (i < piece_count(), asserted), decoded.
  ProfilePiece piece(uint32_t i) const;
  // Its tau_start alone (what the piece search reads).
  int32_t tau_start(uint32_t i) const;

 private:
  ProfileType type_ = ProfileType::kConstant;
  const ProfilePiece* pieces_ = nullptr;  // decoded pieces, or
  Span<const uint8_t> records_;           // the plan's records
  uint32_t count_ = 0;
};

// Checks everything evaluation relies on, so that a validated profile can be evaluated without
// any further check: a known type with its allowed shapes and piece count; tau_start strictly
// increasing from 0, each inv_width the rounded reciprocal of its width; coefficients below 16 in
// magnitude; s(0) = 0, s(1) = 1 and every piece ending exactly where the next begins (bit for
// bit); each piece non-decreasing (to within 2^-32 of slope, the encoder's rounding); and
// ds/dtau below 2^30 everywhere.
// Returns: kOk; kCorruptData for anything else.
[[nodiscard]] Status ValidateProfile(ProfileView profile);

// The plan's POD description of one move's profile.
struct ProfileDesc {
  uint8_t type;          // ProfileType
  uint8_t reserved;      // zero
  uint16_t piece_count;  // 1 .. kMaxProfilePieces
  uint32_t reserved2;    // zero
  ProfilePiece pieces[kMaxProfilePieces];

  // The used pieces as a view (piece_count is clamped to the capacity, so this is memory-safe
  // even before Validate).
  ProfileView view() const {
    const size_t count = piece_count <= kMaxProfilePieces ? piece_count : kMaxProfilePieces;
    return ProfileView(static_cast<ProfileType>(type), Span<const ProfilePiece>(pieces, count));
  }

  // Returns: kOk; kCorruptData when piece_count exceeds the capacity, a reserved field is not
  // zero, or ValidateProfile(view()) fails.
  [[nodiscard]] Status Validate() const;
};

}  // namespace glidepath
