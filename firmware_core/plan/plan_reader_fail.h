// PlanReader's one way to fail: record where (when asked) and pass the status on. Internal.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/plan/plan_error.h"

namespace glidepath {

inline Status Fail(PlanError* error, Status status, PlanField field, uint32_t move, uint32_t index, size_t offset) {
  if (error != nullptr) {
    error->status = status;
    error->field = field;
    error->move = move;
    error->index = index;
    error->byte_offset = static_cast<uint32_t>(offset);
  }
  return status;
}

}  // namespace glidepath
