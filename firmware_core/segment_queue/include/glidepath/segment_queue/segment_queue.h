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
  [[nodiscard]] Result<T*> TryReserve() { return TryReserve(0); }

  // Producer: the free slot `ahead` places after the next one (0: the next), for an item that
  // spans ahead + 1 slots; all of them must be free. The slots are consecutive in the ring's
  // order, not in memory (the ring wraps): ask for each one by its place.
  // Returns: the slot; kFull when fewer than ahead + 1 slots are free.
  [[nodiscard]] Result<T*> TryReserve(uint32_t ahead) {
    const uint32_t write = write_.load(std::memory_order_relaxed);
    const uint32_t read = read_.load(std::memory_order_acquire);
    if (ahead >= capacity_ - (write - read)) return Status::Full();
    return &slots_[(write + ahead) & mask_];
  }

  // Producer: publishes the next `count` slots (filled through TryReserve) at once.
  void Commit(uint32_t count = 1) {
    const uint32_t write = write_.load(std::memory_order_relaxed);
    GLIDEPATH_ASSERT(count >= 1 &&
                     count <= capacity_ - (write - read_.load(std::memory_order_acquire)));
    write_.store(write + count, std::memory_order_release);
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
  [[nodiscard]] Result<const T*> Peek() const { return Peek(0); }

  // Consumer: the published slot `ahead` places after the oldest (0: the oldest).
  // Returns: the slot; kEmpty when fewer than ahead + 1 slots are published.
  [[nodiscard]] Result<const T*> Peek(uint32_t ahead) const {
    const uint32_t read = read_.load(std::memory_order_relaxed);
    if (write_.load(std::memory_order_acquire) - read <= ahead) return Status::Empty();
    return static_cast<const T*>(&slots_[(read + ahead) & mask_]);
  }

  // Consumer: drops the oldest `count` slots.
  // Returns: kOk; kEmpty when fewer than `count` are published (nothing dropped).
  [[nodiscard]] Status DiscardFront(uint32_t count = 1) {
    const uint32_t read = read_.load(std::memory_order_relaxed);
    if (write_.load(std::memory_order_acquire) - read < count) return Status::Empty();
    read_.store(read + count, std::memory_order_release);
    return Status::Ok();
  }

  // Consumer: drops every item pushed so far, in constant time.
  void DiscardAll() {
    read_.store(write_.load(std::memory_order_acquire), std::memory_order_release);
  }

  // Items waiting. Exact from the consumer's side; from the producer's side a lower bound on the
  // free slots (capacity() - size()) that the consumer can only raise.
  uint32_t size() const {
    const uint32_t read = read_.load(std::memory_order_acquire);
    return write_.load(std::memory_order_acquire) - read;
  }
  uint32_t capacity() const { return capacity_; }
  // The free-running counts (modulo 2^32) of slots published (exact from the producer's side) and
  // of slots dropped (the consumer's): where a run of items begins, to drop up to it.
  uint32_t published_count() const { return write_.load(std::memory_order_acquire); }
  uint32_t dropped_count() const { return read_.load(std::memory_order_relaxed); }

 protected:
  SpscQueue(T* slots, uint32_t capacity)
      : slots_(slots), mask_(capacity - 1u), capacity_(capacity) {}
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
