// SetpointsCsvWriter: setpoints.csv, one row per tick, positions as integer counts.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "glidepath/host/certifier/certifier.h"

namespace glidepath::host {

// Writes "tick,time_s,NAME,..." then one row per tick: the tick, its time (tick / tick_hz with
// six decimals, AppendTickTime) and every axis's setpoint, all formatted by integer arithmetic. Buffered; Finish()
// flushes what is left (the destructor does not).
class SetpointsCsvWriter : public TickObserver {
 public:
  SetpointsCsvWriter(std::ostream& out, const std::vector<std::string>& axis_names, uint32_t tick_hz);
  void OnTick(const TickView& tick) override;
  // Writes one row from plain values (for streams without a reference).
  void Row(uint64_t tick, const int32_t* setpoints);
  void Finish();

 private:
  void Flush();

  std::ostream& out_;
  std::size_t axes_;
  uint32_t tick_hz_;
  std::string buffer_;
};

}  // namespace glidepath::host
