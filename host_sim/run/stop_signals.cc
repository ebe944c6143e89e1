// StopSignals: sigaction handlers that only count; the loop does everything else.
#include "glidepath/host/run/stop_signals.h"

#include <signal.h>

namespace glidepath::host {

namespace {

SignalCounter g_signals;
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only touch lock-free atomics");

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void CountStopSignal(int signal) {
  int expected = 0;
  g_signals.first.compare_exchange_strong(expected, signal);
  g_signals.last.store(signal);
  g_signals.count.fetch_add(1);
}

void SetAction(void (*handler)(int)) {
  struct sigaction action = {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking call returns EINTR and the loop goes on
  for (int signal : kStopSignals) sigaction(signal, &action, nullptr);
}

}  // namespace

const SignalCounter& InstallStopSignals() {
  SetAction(CountStopSignal);
  return g_signals;
}

void RestoreStopSignals() { SetAction(SIG_DFL); }

}  // namespace glidepath::host
