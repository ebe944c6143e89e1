// ProgressLine: "ticks done of total, rate" on a terminal, for simulations that take a while.
#pragma once

#include <stdint.h>
#include <stdio.h>

#include <chrono>

namespace glidepath::host {

// Rewrites one line ("sim: 120000/600000 ticks (20%), 95000 ticks/s") at most five times a
// second, starting once the run has taken a second, and clears it at the end. Disabled, it
// prints nothing: ForStderr disables it when stderr is not a terminal, so logs and pipes stay
// clean. It reads the wall clock only for what it prints; the run never depends on it.
class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;

  ProgressLine(FILE* out, bool enabled, uint64_t total_ticks);
  static ProgressLine ForStderr(uint64_t total_ticks);

  // Cheap enough to call every tick: looks at the clock every 1024 ticks.
  void Update(uint64_t done_ticks) {
    if (enabled_ && (done_ticks & 1023u) == 0) Refresh(done_ticks, Clock::now());
  }
  // Ends the line (if one was shown).
  void Finish();

  // For tests: one refresh at a given instant.
  void Refresh(uint64_t done_ticks, Clock::time_point now);
  void set_start(Clock::time_point start) { start_ = start; }
  bool shown() const { return shown_; }

 private:
  FILE* out_;
  bool enabled_;
  uint64_t total_ticks_;
  Clock::time_point start_;
  Clock::time_point last_print_;
  bool shown_ = false;
};

}  // namespace glidepath::host
