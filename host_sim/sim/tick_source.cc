// TickSource: names of the run states, for traces, reports and messages.
#include "glidepath/host/sim/tick_source.h"

namespace glidepath::host {

const char* SourceStateName(SourceState state) {
  switch (state) {
    case SourceState::kRunning: return "running";
    case SourceState::kUnderrun: return "underrun";
    case SourceState::kStopping: return "stopping";
    case SourceState::kStopped: return "stopped";
    case SourceState::kFinished: return "finished";
  }
  return "unknown";
}

}  // namespace glidepath::host
