// Plan encoding: the host's side of plan.bin (firmware_core/plan/plan_format.h), and plan.h.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "glidepath/arclength/arc_table_pods.h"
#include "glidepath/curve/curve_pods.h"
#include "glidepath/plan/plan_format.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath::host {

// One move, as the records the core reads: a curve move, or (knots not empty) a segments move,
// whose curve, table and profile are empty.
struct EncodedMove {
  uint32_t ticks = 0;
  uint32_t dwell_ticks = 0;
  uint32_t trigger_ticks = 0;
  uint32_t piece_count = 0;
  std::vector<CurveCoeffs> curve;  // piece_count * axis_count, piece-major
  std::vector<ArcTableSpanDesc> spans;
  std::vector<ArcTableEntry> entries;
  ProfileType profile_type = ProfileType::kConstant;
  std::vector<ProfilePiece> profile_pieces;
  std::vector<PlanRun> runs;  // segment lengths; sum of segment_ticks * count == ticks
  // A segments move: the start knot of every axis, then each segment's end knot, axis by axis
  // ((sum of run counts + 1) x axis count of them).
  std::vector<PlanKnot> knots;
};

struct PlanContents {
  uint32_t tick_hz = 0;
  std::vector<PlanAxis> axes;
  std::vector<EncodedMove> moves;
};

// The plan.bin bytes: header (totals and maxima computed here), axes, moves, CRC-32.
// Throws std::length_error when the plan exceeds the format's 32-bit sizes.
std::vector<uint8_t> EncodePlan(const PlanContents& plan);

// The plan's CRC-32 (the core's Crc32: reflected polynomial 0xEDB88320, initial and final
// complement), eight bytes at a time against eight 256-entry tables: the host encodes a move's
// records again for each sampler pass, and the core's nibble-table CRC, kept small for flash,
// took a tenth of the planning time of a long chain.
uint32_t PlanCrc32(const uint8_t* data, std::size_t size);

// The same bytes as a C header for firmware: a `static const uint8_t NAME[]` aligned to 8 bytes
// and a `NAME_size` constant. NAME must be a C identifier.
std::string PlanAsCHeader(const std::vector<uint8_t>& bytes, const std::string& name);
// The same written to `out` as it is made (a large plan's header is never held as one string).
void WritePlanAsCHeader(std::ostream& out, const std::vector<uint8_t>& bytes,
                        const std::string& name);

// The FNV-1a 64-bit hash, the stream checksum of summary.json.
class Fnv1a64 {
 public:
  void Update(const uint8_t* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) {
      state_ ^= data[i];
      state_ *= 0x100000001b3ull;
    }
  }
  // The little-endian bytes of v.
  void UpdateInt32(int32_t v) {
    const uint32_t u = static_cast<uint32_t>(v);
    const uint8_t bytes[4] = {static_cast<uint8_t>(u), static_cast<uint8_t>(u >> 8), static_cast<uint8_t>(u >> 16),
                              static_cast<uint8_t>(u >> 24)};
    Update(bytes, 4);
  }
  uint64_t value() const { return state_; }
  // 16 lowercase hex digits.
  std::string Hex() const;

 private:
  uint64_t state_ = 0xcbf29ce484222325ull;
};

}  // namespace glidepath::host
