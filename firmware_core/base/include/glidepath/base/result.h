// Result<T>: a value or a non-ok Status, for core calls that produce something.
#pragma once

#include "glidepath/base/assert.h"
#include "glidepath/base/status.h"

namespace glidepath {

// Holds either a T (status ok) or the reason there is none. T must be default-constructible and
// copyable, which every core value type is; no heap, no exceptions.
template <typename T>
class [[nodiscard]] Result {
 public:
  constexpr Result(const T& value) : value_(value) {}  // NOLINT: implicit by design
  constexpr Result(Status status) : status_(status) {  // NOLINT: implicit by design
    GLIDEPATH_ASSERT(!status.ok());
  }

  constexpr bool ok() const { return status_.ok(); }
  constexpr Status status() const { return status_; }

  // The value; calling it on a failed result is a bug.
  constexpr const T& value() const {
    GLIDEPATH_ASSERT(ok());
    return value_;
  }
  constexpr T& value() {
    GLIDEPATH_ASSERT(ok());
    return value_;
  }
  constexpr const T& operator*() const { return value(); }
  constexpr const T* operator->() const { return &value(); }

  constexpr T value_or(const T& fallback) const { return ok() ? value_ : fallback; }

 private:
  Status status_;
  T value_{};
};

}  // namespace glidepath
