// TraceCsvWriter: trace.csv, one row per tick: setpoint, actual position and following error.
#pragma once

#include <stdint.h>
#include <ostream>
#include <string>
#include <vector>

#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/trace.h"

namespace glidepath::host {

// Header `tick,time_s,` then per axis `NAME_setpoint,NAME_actual,NAME_error`, then
// `trigger,state`. Setpoints are integer counts; actual position and following error are
// counts with three decimals; time_s has six. Rows are formatted by integer arithmetic (not
// printf), so that an hour's trace costs little and reads the same everywhere.
class TraceCsvWriter final : public TraceSink {
 public:
  TraceCsvWriter(std::ostream& out, const SimProgram& program);
  ~TraceCsvWriter() override;

  void Row(const TraceRow& row) override;
  // Writes what is buffered (the stream's state tells whether it worked).
  void Flush();

 private:
  std::ostream& out_;
  uint32_t tick_hz_;
  std::string buffer_;
};

// Appends round(value * 1000) / 1000 with exactly three decimals ("-0.250", "12.000").
void AppendMilli(std::string& out, double value);

}  // namespace glidepath::host
