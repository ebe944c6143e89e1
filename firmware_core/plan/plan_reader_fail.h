// PlanReader's one way to fail: record where (when asked) and pass the status on. Internal.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/plan/plan_error.h"

namespace glidepath {

// Out of line (plan_reader.cc): the reader fails from some fifty places, each an inlined copy.
__attribute__((noinline)) Status Fail(PlanError* error, Status status, PlanField field, uint32_t move,
                                     uint32_t index, size_t offset);

}  // namespace glidepath
