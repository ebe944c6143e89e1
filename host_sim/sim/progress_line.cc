// ProgressLine: a carriage-return line on a terminal, refreshed at most five times a second.
#include "glidepath/host/sim/progress_line.h"

#include <unistd.h>

#include <cstdio>

namespace glidepath::host {

ProgressLine::ProgressLine(FILE* out, bool enabled, uint64_t total_ticks)
    : out_(out), enabled_(enabled), total_ticks_(total_ticks), start_(Clock::now()) {}

ProgressLine ProgressLine::ForStderr(uint64_t total_ticks) {
  return ProgressLine(stderr, isatty(fileno(stderr)) == 1, total_ticks);
}

void ProgressLine::Refresh(uint64_t done_ticks, Clock::time_point now) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 1.0) return;
  if (shown_ && now - last_print_ < std::chrono::milliseconds(200)) return;
  last_print_ = now;
  shown_ = true;
  const double percent = total_ticks_ == 0 ? 100.0 : 100.0 * done_ticks / total_ticks_;
  std::fprintf(out_, "\rsim: %llu/%llu ticks (%.0f%%), %.0f ticks/s\x1b[K",
               static_cast<unsigned long long>(done_ticks),
               static_cast<unsigned long long>(total_ticks_), percent, done_ticks / elapsed);
  std::fflush(out_);
}

void ProgressLine::Finish() {
  if (!shown_) return;
  std::fprintf(out_, "\r\x1b[K");
  std::fflush(out_);
  shown_ = false;
}

}  // namespace glidepath::host
