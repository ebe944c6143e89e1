// Validation of a profile descriptor: every invariant that evaluation relies on, checked once.
#include "glidepath/profile/profile_desc.h"

#include "glidepath/base/wide.h"

namespace glidepath {

namespace {

constexpr int32_t kTauOne = int32_t{1} << 30;
constexpr int64_t kCoeffOne = int64_t{1} << 40;
// Coefficients stay below 16: Horner's partial sums then stay below 2^46.
constexpr int64_t kCoeffLimit = int64_t{1} << 44;
// Slack on a piece's local slope ds/dx for the encoder's rounding (2^-32, raw Q24.40).
constexpr int64_t kSlopeSlack = int64_t{1} << 8;

size_t MaxPieces(ProfileType type) {
  switch (type) {
    case ProfileType::kConstant:
      return 1;
    case ProfileType::kEase:
      return 3;
    case ProfileType::kAccel:
      return 3;
    case ProfileType::kTable:
      return kMaxPlanProfilePieces;
    case ProfileType::kTrapezoid:
      return 3;
    case ProfileType::kScurve:
      return 7;
  }
  return 0;
}

bool ShapeAllowed(ProfileType type, uint8_t shape) {
  if (shape == static_cast<uint8_t>(PieceShape::kCubic)) return true;
  const bool sine = shape == static_cast<uint8_t>(PieceShape::kSineRise) ||
                    shape == static_cast<uint8_t>(PieceShape::kSineFall);
  return sine && type == ProfileType::kEase;
}

int64_t Abs(int64_t v) { return v < 0 ? -v : v; }

// inv_width must be round(2^62 / width): |inv_width * width - 2^62| <= width / 2, that is the
// product's high word 0 and its low word within width / 2 of 2^62 (nothing can overflow).
bool ReciprocalMatches(int64_t inv_width, int32_t width) {
  if (inv_width <= 0) return false;
  const Int128 product = MulU64(static_cast<uint64_t>(inv_width), static_cast<uint64_t>(width));
  constexpr uint64_t kTarget = uint64_t{1} << 62;
  const uint64_t half = static_cast<uint64_t>(width) / 2;
  return product.hi == 0 && product.lo >= kTarget - half && product.lo <= kTarget + half;
}

// ds/dtau = (local slope) * inv_width / 2^72 must stay below 2^30: local slope * inv_width < 2^102,
// the product's high word below 2^38 (both factors are non-negative).
bool SlopeFits(int64_t local_slope_bound, int64_t inv_width) {
  const Int128 product =
      MulU64(static_cast<uint64_t>(local_slope_bound), static_cast<uint64_t>(inv_width));
  return product.hi < int64_t{1} << 38;
}

// The local slope of a cubic, c1 + 2 c2 x + 3 c3 x^2, is at least -kSlopeSlack on [0, 1].
bool CubicNonDecreasing(const int64_t c[4]) {
  const int64_t at0 = c[1];
  const int64_t at1 = c[1] + 2 * c[2] + 3 * c[3];
  if (at0 < -kSlopeSlack || at1 < -kSlopeSlack) return false;
  // An interior minimum exists when the parabola opens upwards with its vertex -c2/(3 c3)
  // inside (0, 1).
  if (c[3] > 0 && c[2] < 0 && c[2] > -3 * c[3]) {
    // min = c1 - c2^2 / (3 c3) >= -slack  <=>  3 c3 (c1 + slack) >= c2^2
    const Int128 lhs = MulS64(3 * c[3], c[1] + kSlopeSlack);
    const Int128 rhs = MulS64(c[2], c[2]);
    if (lhs < rhs) return false;
  }
  return true;
}

// *end_value gets the piece's value at its end, where the next piece must start.
Status ValidatePiece(ProfileType type, const ProfilePiece& piece, int32_t width,
                     int64_t* end_value_out) {
  if (!ShapeAllowed(type, piece.shape)) return Status::CorruptData();
  if (piece.reserved[0] != 0 || piece.reserved[1] != 0 || piece.reserved[2] != 0) {
    return Status::CorruptData();
  }
  if (!ReciprocalMatches(piece.inv_width, width)) return Status::CorruptData();
  const int64_t* c = piece.coeff;
  for (int i = 0; i < 4; ++i) {
    if (c[i] > kCoeffLimit || c[i] < -kCoeffLimit) return Status::CorruptData();
  }
  if (c[0] < 0 || c[0] > kCoeffOne) return Status::CorruptData();
  int64_t end_value = 0;
  int64_t slope_bound = 0;
  if (piece.shape == static_cast<uint8_t>(PieceShape::kCubic)) {
    if (!CubicNonDecreasing(c)) return Status::CorruptData();
    end_value = c[0] + c[1] + c[2] + c[3];
    slope_bound = Abs(c[1]) + 2 * Abs(c[2]) + 3 * Abs(c[3]);
  } else {
    // Sine pieces: amplitude c1 >= 0, nothing else; their local slope is at most c1 pi / 2.
    if (c[1] < 0 || c[2] != 0 || c[3] != 0) return Status::CorruptData();
    end_value = c[0] + c[1];
    slope_bound = 2 * c[1];
  }
  if (!SlopeFits(slope_bound, piece.inv_width)) return Status::CorruptData();
  *end_value_out = end_value;
  return Status::Ok();
}

}  // namespace

const char* ProfileTypeName(ProfileType type) {
  switch (type) {
    case ProfileType::kConstant:
      return "constant";
    case ProfileType::kEase:
      return "ease";
    case ProfileType::kAccel:
      return "accel";
    case ProfileType::kTable:
      return "table";
    case ProfileType::kTrapezoid:
      return "trapezoid";
    case ProfileType::kScurve:
      return "scurve";
  }
  return nullptr;
}

ProfilePiece LoadProfilePieceRecord(const uint8_t* record) {
  ProfilePiece out;  // every field set below
  out.tau_start = LoadI32LE(record);
  out.shape = record[4];
  for (size_t i = 0; i < 3; ++i) out.reserved[i] = record[5 + i];
  out.inv_width = LoadI64LE(record + 8);
  for (size_t i = 0; i < 4; ++i) out.coeff[i] = LoadI64LE(record + 16 + 8 * i);
  return out;
}

ProfilePiece ProfileView::piece(uint32_t i) const {
  GLIDEPATH_ASSERT(i < count_);
  if (pieces_ != nullptr) return pieces_[i];
  // The record lies inside records_: count_ is derived from its size.
  return LoadProfilePieceRecord(records_.data() + size_t{i} * kProfilePieceRecordBytes);
}

int32_t ProfileView::tau_start(uint32_t i) const {
  GLIDEPATH_ASSERT(i < count_);
  if (pieces_ != nullptr) return pieces_[i].tau_start;
  return LoadI32LE(records_.data() + size_t{i} * kProfilePieceRecordBytes);
}

Status ValidateProfile(ProfileView profile) {
  const uint32_t count = profile.piece_count();
  if (count == 0 || count > MaxPieces(profile.type())) return Status::CorruptData();
  // One piece decoded at a time, so that a profile in flash is checked where it lies. Each piece
  // starts where the one before it ended (the first at tau 0 and value 0) and is as wide as the
  // gap to the next one's start; the last ends at tau 1 and value 1.
  int64_t start_value = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const ProfilePiece piece = profile.piece(i);
    const int32_t end = i + 1 == count ? kTauOne : profile.tau_start(i + 1);
    if ((i == 0 && piece.tau_start != 0) || piece.tau_start < 0 || end <= piece.tau_start ||
        end > kTauOne || piece.coeff[0] != start_value) {
      return Status::CorruptData();
    }
    GLIDEPATH_TRY(ValidatePiece(profile.type(), piece, end - piece.tau_start, &start_value));
  }
  return start_value == kCoeffOne ? Status::Ok() : Status::CorruptData();
}

Status ProfileDesc::Validate() const {
  if (reserved != 0 || reserved2 != 0) return Status::CorruptData();
  if (piece_count == 0 || piece_count > kMaxProfilePieces) return Status::CorruptData();
  return ValidateProfile(view());
}

}  // namespace glidepath
