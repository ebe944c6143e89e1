// The profile stage's rounded product, shared by the profile's evaluation and the quarter sine.
// Internal.
#pragma once

#include <stdint.h>

namespace glidepath {
namespace profile_detail {

// a * b / 2^shift rounded by the project's rule (shift in 0..126), where the caller's bounds keep
// the result within int64. One copy (evaluate_profile.cc): the quarter sine's own copy, with the
// 128-bit product and shift inlined into it, took 0.2 KB more.
int64_t MulShift(int64_t a, int64_t b, int shift);

}  // namespace profile_detail
}  // namespace glidepath
