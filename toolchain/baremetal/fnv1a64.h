// Fnv1a64: FNV-1a, 64 bits, over the little-endian bytes of int32 values (host_sim's Fnv1a64),
// the stream checksum every bare-metal image prints.
#pragma once

#include <stdint.h>

namespace glidepath::baremetal {

class Fnv1a64 {
 public:
  void AddInt32(int32_t v) {
    const uint32_t u = static_cast<uint32_t>(v);
    for (int shift = 0; shift < 32; shift += 8) {
      state_ ^= (u >> shift) & 0xFFu;
      state_ *= 0x100000001b3ull;
    }
  }
  uint64_t value() const { return state_; }

 private:
  uint64_t state_ = 0xcbf29ce484222325ull;
};

}  // namespace glidepath::baremetal
