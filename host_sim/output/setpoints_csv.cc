// SetpointsCsvWriter: rows formatted by csv_format.h (integers only) into a large buffer.
#include "glidepath/host/output/setpoints_csv.h"

#include "glidepath/host/output/csv_format.h"

namespace glidepath::host {

namespace {
constexpr std::size_t kFlushBytes = 1 << 20;
}

SetpointsCsvWriter::SetpointsCsvWriter(std::ostream& out, const std::vector<std::string>& axis_names, uint32_t tick_hz)
    : out_(out), axes_(axis_names.size()), tick_hz_(tick_hz) {
  buffer_ = "tick,time_s";
  for (const std::string& name : axis_names) buffer_ += "," + CsvHeaderCell(name);
  buffer_ += "\n";
  buffer_.reserve(kFlushBytes + 4096);
}

void SetpointsCsvWriter::OnTick(const TickView& tick) {
  int32_t values[16];
  for (std::size_t a = 0; a < axes_; ++a) values[a] = (*tick.setpoints)[a].position;
  Row(tick.tick, values);
}

void SetpointsCsvWriter::Row(uint64_t tick, const int32_t* setpoints) {
  AppendUnsigned(buffer_, tick);
  buffer_ += ',';
  AppendTickTime(buffer_, tick, tick_hz_);
  for (std::size_t a = 0; a < axes_; ++a) {
    buffer_ += ',';
    AppendSigned(buffer_, setpoints[a]);
  }
  buffer_ += '\n';
  if (buffer_.size() >= kFlushBytes) Flush();
}

void SetpointsCsvWriter::Flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

void SetpointsCsvWriter::Finish() { Flush(); }

}  // namespace glidepath::host
