// TraceCsvWriter: integer formatting into a buffer, flushed in large writes.
#include "glidepath/host/output/trace_csv.h"

#include <cmath>

namespace glidepath::host {

namespace {

void AppendUnsigned(std::string& out, uint64_t value) {
  char digits[24];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  while (n > 0) out += digits[--n];
}

void AppendSigned(std::string& out, int64_t value) {
  if (value < 0) {
    out += '-';
    AppendUnsigned(out, static_cast<uint64_t>(-(value + 1)) + 1);
  } else {
    AppendUnsigned(out, static_cast<uint64_t>(value));
  }
}

// `value` / 10^decimals with all decimals written.
void AppendScaled(std::string& out, int64_t value, int decimals, int64_t scale) {
  if (value < 0) out += '-';
  const uint64_t magnitude = value < 0 ? static_cast<uint64_t>(-(value + 1)) + 1 : static_cast<uint64_t>(value);
  AppendUnsigned(out, magnitude / static_cast<uint64_t>(scale));
  out += '.';
  uint64_t fraction = magnitude % static_cast<uint64_t>(scale);
  char digits[20];
  for (int i = decimals - 1; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + fraction % 10);
    fraction /= 10;
  }
  out.append(digits, static_cast<size_t>(decimals));
}

constexpr size_t kFlushBytes = 1 << 16;

}  // namespace

void AppendMilli(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "nan";
    return;
  }
  AppendScaled(out, std::llround(value * 1000.0), 3, 1000);
}

TraceCsvWriter::TraceCsvWriter(std::ostream& out, const SimProgram& program)
    : out_(out), tick_hz_(program.tick_hz) {
  buffer_ = "tick,time_s";
  for (const SimAxis& axis : program.axes) {
    buffer_ += "," + axis.name + "_setpoint," + axis.name + "_actual," + axis.name + "_error";
  }
  buffer_ += ",trigger,state\n";
}

TraceCsvWriter::~TraceCsvWriter() { Flush(); }

void TraceCsvWriter::Row(const TraceRow& row) {
  AppendUnsigned(buffer_, row.tick);
  buffer_ += ',';
  // Microseconds, exact for every rate that divides 10^6 and rounded to nearest otherwise.
  const uint64_t micros = row.tick / tick_hz_ * 1000000 + (row.tick % tick_hz_ * 1000000 + tick_hz_ / 2) / tick_hz_;
  AppendScaled(buffer_, static_cast<int64_t>(micros), 6, 1000000);
  for (size_t i = 0; i < row.axis_count; ++i) {
    const TraceAxis& a = row.axes[i];
    buffer_ += ',';
    AppendSigned(buffer_, a.setpoint);
    buffer_ += ',';
    AppendMilli(buffer_, a.actual);
    buffer_ += ',';
    AppendMilli(buffer_, a.following_error);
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
