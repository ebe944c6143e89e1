// PlanError: where in a plan blob validation failed, so that a host can name the field.
#pragma once

#include <stdint.h>

#include "glidepath/base/status.h"

namespace glidepath {

// The part of the blob that failed.
enum class PlanField : uint8_t {
  kNone = 0,
  kSize,  // shorter than a header, or total bytes differs from the blob's size
  kMagic,
  kVersion,
  kHeader,  // header bytes, reserved fields, axis or move count, tick rate
  kChecksum,
  kCapacity,    // the plan needs more than the runtime's capacities (axes: kFull)
  kAxis,        // an axis record
  kMoveRecord,  // a move's framing: sizes, counts, ticks, trigger, reserved fields
  kCurve,       // curve records, or pieces that do not meet
  kTable,       // arc-length table records
  kProfile,     // profile pieces
  kRuns,        // segment runs
  kJoin,        // the move does not start where the one before it ends
  kTotals,      // header totals or maxima that the moves do not match
  kSegments,    // a segments move's knots (plan_format.h)
  kChunk,       // a streamed plan's chunk failed its checks (ChunkStream::fault() says which)
};

// A stable lower-case name, used in messages and as a JSON-pointer-like token.
const char* PlanFieldName(PlanField field);

// What went wrong and where: the status, the field, the move (for move fields) and the axis or
// record index inside it when one is known.
struct PlanError {
  Status status;
  PlanField field = PlanField::kNone;
  uint32_t move = 0;
  uint32_t index = 0;
  uint32_t byte_offset = 0;  // where in the blob the failing part starts
};

}  // namespace glidepath
