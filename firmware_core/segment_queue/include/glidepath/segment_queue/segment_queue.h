// SegmentQueue<T, Capacity>: a fixed-capacity single-producer single-consumer ring, lock-free.
#pragma once

#include <stdint.h>

#include <atomic>

#include "glidepath/base/result.h"
#include "glidepath/base/status.h"

namespace glidepath {

// The capacity-free part, so that code can take an SpscQueue<T>& whatever the capacity.
//
// One producer (say the main loop) and one consumer (say the tick interrupt). Each side owns one
// free-running 32-bit counter: `write_` counts items pushed, `read_` items popped. A side stores
// only its own counter (release, after touching the slot) and loads the other's (acquire, before
// touching the slot), so the queue needs nothing but 32-bit atomic loads and stores, which is
// all a Cortex-M0+ has. Counters wrap modulo 2^32; the capacity is a power of two, so
// `write_ - read_` is the fill level throughout.
template <typename T>
class SpscQueue {
 public:
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  // Producer: copies `item` in.
  // Returns: kOk; kFull when every slot holds an unread item.
  [[nodiscard]] Status TryPush(const T& item) {
    Result<T*> slot = TryReserve();
    if (!slot.ok()) return slot.status();
    **slot = item;
    Commit();
    return Status::Ok();
  }

  // Producer: the next free slot, to be filled in place and then published with Commit().
  // Returns: the slot; kFull.
  [[nodiscard]] Result<T*> TryReserve() {
    const uint32_t write = write_.load(std::memory_order_relaxed);
    const uint32_t read = read_.load(std::memory_order_acquire);
    if (write - read == capacity_) return Status::Full();
    return &slots_[write & mask_];
  }

  // Producer: publishes the slot that TryReserve() returned.
  void Commit() {
    const uint32_t write = write_.load(std::memory_order_relaxed);
    GLIDEPATH_ASSERT(write - read_.load(std::memory_order_acquire) < capacity_);
    write_.store(write + 1u, std::memory_order_release);
  }

  // Consumer: moves the oldest item out.
  // Returns: kOk; kEmpty.
  [[nodiscard]] Status TryPop(T& out) {
    Result<const T*> front = Peek();
    if (!front.ok()) return front.status();
    out = **front;
    return DiscardFront();
  }

  // Consumer: the oldest item, left in its slot until DiscardFront() (the producer cannot
  // overwrite it before then).
  // Returns: the item; kEmpty.
  [[nodiscard]] Result<const T*> Peek() const {
    const uint32_t read = read_.load(std::memory_order_relaxed);
    if (write_.load(std::memory_order_acquire) == read) return Status::Empty();
    return static_cast<const T*>(&slots_[read & mask_]);
  }

  // Consumer: drops the oldest item.
  // Returns: kOk; kEmpty.
  [[nodiscard]] Status DiscardFront() {
    const uint32_t read = read_.load(std::memory_order_relaxed);
    if (write_.load(std::memory_order_acquire) == read) return Status::Empty();
    read_.store(read + 1u, std::memory_order_release);
    return Status::Ok();
  }

  // Consumer: drops every item pushed so far, in constant time.
  void DiscardAll() { read_.store(write_.load(std::memory_order_acquire), std::memory_order_release); }

  // Items waiting. Exact from the consumer's side; from the producer's side a lower bound on the
  // free slots (capacity() - size()) that the consumer can only raise.
  uint32_t size() const {
    const uint32_t read = read_.load(std::memory_order_acquire);
    return write_.load(std::memory_order_acquire) - read;
  }
  uint32_t capacity() const { return capacity_; }

 protected:
  SpscQueue(T* slots, uint32_t capacity) : slots_(slots), mask_(capacity - 1u), capacity_(capacity) {}
  ~SpscQueue() = default;

 private:
#if !defined(__ARM_ARCH_6M__)
  static_assert(std::atomic<uint32_t>::is_always_lock_free, "32-bit atomics must be lock-free");
#endif
  T* const slots_;
  const uint32_t mask_;
  const uint32_t capacity_;
  std::atomic<uint32_t> write_{0};
  std::atomic<uint32_t> read_{0};
};

// The queue with its storage. Capacity is a power of two, at least 2.
template <typename T, uint32_t Capacity>
class SegmentQueue : public SpscQueue<T> {
  static_assert(Capacity >= 2, "Capacity must be at least 2");
  static_assert((Capacity & (Capacity - 1u)) == 0, "Capacity must be a power of two");
  static_assert(Capacity <= (uint32_t{1} << 31), "Capacity must fit the 32-bit counters");

 public:
  SegmentQueue() : SpscQueue<T>(storage_, Capacity) {}

 private:
  T storage_[Capacity];
};

}  // namespace glidepath
