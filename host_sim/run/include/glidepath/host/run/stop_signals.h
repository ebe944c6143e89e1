// StopSignals: SIGINT, SIGTERM and SIGHUP counted into a SignalCounter for the runtime loop.
#pragma once

#include "glidepath/host/sim/simulation.h"

namespace glidepath::host {

// Installs handlers for SIGINT, SIGTERM and SIGHUP that do nothing but count the signal into
// the returned counter (lock-free atomics, async-signal-safe); the loop answers them between
// ticks (SimRunOptions::signals). The handlers stay until RestoreStopSignals. Without them a
// signal would kill the process with the drives enabled and partial files on disk.
const SignalCounter& InstallStopSignals();

// Puts the default actions back.
void RestoreStopSignals();

}  // namespace glidepath::host
