// Span<T>: a pointer and a length, the core's way to pass arrays without owning them.
#pragma once

#include <stddef.h>

#include "glidepath/base/assert.h"

namespace glidepath {

template <typename T>
class Span {
 public:
  constexpr Span() = default;
  constexpr Span(T* data, size_t size) : data_(data), size_(size) {}
  template <size_t N>
  constexpr Span(T (&array)[N]) : data_(array), size_(N) {}  // NOLINT: implicit by design

  constexpr T* data() const { return data_; }
  constexpr size_t size() const { return size_; }
  constexpr bool empty() const { return size_ == 0; }
  constexpr T& operator[](size_t i) const {
    GLIDEPATH_ASSERT(i < size_);
    return data_[i];
  }
  constexpr T* begin() const { return data_; }
  constexpr T* end() const { return data_ + size_; }
  constexpr Span first(size_t n) const {
    GLIDEPATH_ASSERT(n <= size_);
    return Span(data_, n);
  }
  constexpr Span subspan(size_t offset, size_t n) const {
    GLIDEPATH_ASSERT(offset <= size_ && n <= size_ - offset);
    return Span(data_ + offset, n);
  }

 private:
  T* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace glidepath
