// TraceCsvWriter: trace.csv, one row per tick: setpoint, actual position and following error.
#pragma once

#include <stdint.h>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "glidepath/host/output/csv_format.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/trace.h"

namespace glidepath::host {

// Header `tick,time_s,` then per axis `NAME_setpoint,NAME_actual,NAME_error` (and `NAME_load`
// for an axis whose `load_columns` entry is true: the load on its resonance), then
// `trigger,state`. Setpoints are integer counts; actual position and following error are
// counts with three decimals, and so is the load; time_s has six. Rows are formatted by integer
// arithmetic (not printf), so that an hour's trace costs little and reads the same everywhere. With
// `every` N > 1 only every N-th tick is written (tick % N == 0), and every tick whose state differs
// from the tick before it (so that an underrun or a stop is never lost to the decimation).
class TraceCsvWriter final : public TraceSink {
 public:
  TraceCsvWriter(std::ostream& out, const SimProgram& program, uint32_t every = 1,
                 std::vector<bool> load_columns = {});
  ~TraceCsvWriter() override;

  void Row(const TraceRow& row) override;
  // Writes what is buffered (the stream's state tells whether it worked).
  void Flush();

 private:
  std::ostream& out_;
  uint32_t tick_hz_;
  uint32_t every_;
  std::vector<bool> load_columns_;  // per axis (empty: none)
  std::optional<SourceState> last_state_;
  std::string buffer_;
};

}  // namespace glidepath::host
