// PlanReader's one way to fail: record where (when asked) and pass the status on. Internal.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/plan/plan_error.h"

namespace glidepath {

// Out of line (plan_reader.cc): the reader fails from some fifty places, each an inlined copy.
__attribute__((noinline)) Status Fail(PlanError* error, Status status, PlanField field,
                                      uint32_t move, uint32_t index, size_t offset);

// Fail with kCorruptData, the reader's usual failure (index 0, or `index`): four or five arguments,
// in registers but one, where Fail's six put two on the stack at each of some thirty call sites.
__attribute__((noinline)) Status Corrupt(PlanError* error, PlanField field, uint32_t move,
                                         size_t offset);
__attribute__((noinline)) Status CorruptAt(PlanError* error, PlanField field, uint32_t move,
                                           uint32_t index, size_t offset);

// The source's failure as a plan error at `offset`: a chunk fault, a move too large for the
// buffer, or (passed on as it is) bytes that have not arrived yet.
inline Status SourceFail(PlanError* error, Status status, uint32_t move, size_t offset) {
  if (status == Status::Unavailable()) return status;
  const PlanField field = status == Status::OutOfRange() ? PlanField::kCapacity : PlanField::kChunk;
  return Fail(error, status, field, move, 0, offset);
}

}  // namespace glidepath
