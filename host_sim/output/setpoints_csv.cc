// SetpointsCsvWriter: rows formatted with std::to_chars into a large buffer.
#include "glidepath/host/output/setpoints_csv.h"

#include <charconv>

namespace glidepath::host {

namespace {
constexpr std::size_t kFlushBytes = 1 << 20;
}

SetpointsCsvWriter::SetpointsCsvWriter(std::ostream& out, const std::vector<std::string>& axis_names, uint32_t tick_hz)
    : out_(out), axes_(axis_names.size()), tick_hz_(tick_hz) {
  buffer_ = "tick,time_s";
  for (const std::string& name : axis_names) buffer_ += "," + name;
  buffer_ += "\n";
  buffer_.reserve(kFlushBytes + 4096);
}

void SetpointsCsvWriter::OnTick(const TickView& tick) {
  int32_t values[16];
  for (std::size_t a = 0; a < axes_; ++a) values[a] = (*tick.setpoints)[a].position;
  Row(tick.tick, values);
}

void SetpointsCsvWriter::Row(uint64_t tick, const int32_t* setpoints) {
  char text[32];
  auto put = [&](auto value) {
    const std::to_chars_result r = std::to_chars(text, text + sizeof text, value);
    buffer_.append(text, r.ptr);
  };
  put(tick);
  buffer_ += ',';
  put(static_cast<double>(tick) / tick_hz_);
  for (std::size_t a = 0; a < axes_; ++a) {
    buffer_ += ',';
    put(setpoints[a]);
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
