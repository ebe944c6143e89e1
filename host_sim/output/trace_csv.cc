// TraceCsvWriter: rows formatted by csv_format.h into a buffer, flushed in large writes.
#include "glidepath/host/output/trace_csv.h"

#include <utility>

#include "glidepath/host/output/csv_format.h"

namespace glidepath::host {

namespace {
constexpr size_t kFlushBytes = 1 << 16;
}  // namespace

TraceCsvWriter::TraceCsvWriter(std::ostream& out, const SimProgram& program, uint32_t every,
                               std::vector<bool> load_columns)
    : out_(out),
      tick_hz_(program.tick_hz),
      every_(every == 0 ? 1 : every),
      load_columns_(std::move(load_columns)) {
  load_columns_.resize(program.axes.size(), false);
  buffer_ = "tick,time_s";
  for (size_t i = 0; i < program.axes.size(); ++i) {
    const std::string& name = program.axes[i].name;
    for (const char* column : {"_setpoint", "_actual", "_error"})
      buffer_ += "," + CsvHeaderCell(name + column);
    if (load_columns_[i]) buffer_ += "," + CsvHeaderCell(name + "_load");
  }
  buffer_ += ",trigger,state\n";
}

TraceCsvWriter::~TraceCsvWriter() { Flush(); }

void TraceCsvWriter::Row(const TraceRow& row) {
  const bool state_changed = !last_state_ || *last_state_ != row.state;
  last_state_ = row.state;
  if (row.tick % every_ != 0 && !state_changed) return;
  AppendUnsigned(buffer_, row.tick);
  buffer_ += ',';
  AppendTickTime(buffer_, row.tick, tick_hz_);
  for (size_t i = 0; i < row.axis_count; ++i) {
    const TraceAxis& a = row.axes[i];
    buffer_ += ',';
    AppendSigned(buffer_, a.setpoint);
    buffer_ += ',';
    AppendMilli(buffer_, a.actual);
    buffer_ += ',';
    AppendMilli(buffer_, a.following_error);
    if (load_columns_[i]) {
      buffer_ += ',';
      AppendMilli(buffer_, a.load);
    }
  }
  buffer_ += row.trigger ? ",1," : ",0,";
  buffer_ += SourceStateName(row.state);
  buffer_ += '\n';
  if (buffer_.size() >= kFlushBytes) Flush();
}

void TraceCsvWriter::Flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

}  // namespace glidepath::host
