// csv_bench: setpoints.csv and trace.csv rows per second, each writer beside the per-row
// std::to_chars(double) formatting of time_s that setpoints.csv used before (the baseline).
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdint>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include "glidepath/host/output/setpoints_csv.h"
#include "glidepath/host/output/trace_csv.h"

namespace {

// Discards what it is given: the benchmark measures formatting, not the disk.
class NullBuf final : public std::streambuf {
 protected:
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
};

constexpr int kAxes = 6;
constexpr uint32_t kTickHz = 10000;

int32_t Setpoint(uint64_t tick, int axis) { return static_cast<int32_t>(tick * 37 + static_cast<uint64_t>(axis) * 100003) - 5000000; }

// The rows as setpoints.csv was formatted before: to_chars for every value, time_s a double.
void BM_SetpointsRowsToCharsBaseline(benchmark::State& state) {
  std::string buffer;
  uint64_t tick = 0;
  for (auto _ : state) {
    char text[32];
    auto put = [&](auto value) { buffer.append(text, std::to_chars(text, text + sizeof text, value).ptr); };
    put(tick);
    buffer += ',';
    put(static_cast<double>(tick) / kTickHz);
    for (int a = 0; a < kAxes; ++a) {
      buffer += ',';
      put(Setpoint(tick, a));
    }
    buffer += '\n';
    if (buffer.size() > (1 << 20)) buffer.clear();
    ++tick;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SetpointsRowsToCharsBaseline);

void BM_SetpointsCsvWriterRows(benchmark::State& state) {
  NullBuf null;
  std::ostream out(&null);
  glidepath::host::SetpointsCsvWriter writer(out, {"x", "y", "z", "a", "b", "c"}, kTickHz);
  uint64_t tick = 0;
  int32_t row[kAxes];
  for (auto _ : state) {
    for (int a = 0; a < kAxes; ++a) row[a] = Setpoint(tick, a);
    writer.Row(tick++, row);
  }
  writer.Finish();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SetpointsCsvWriterRows);

void BM_TraceCsvWriterRows(benchmark::State& state) {
  NullBuf null;
  std::ostream out(&null);
  glidepath::host::SimProgram program;
  program.tick_hz = kTickHz;
  program.axes.resize(kAxes);
  for (int a = 0; a < kAxes; ++a) program.axes[a].name = std::string(1, static_cast<char>('a' + a));
  glidepath::host::TraceCsvWriter writer(out, program, static_cast<uint32_t>(state.range(0)));
  glidepath::host::TraceRow row;
  row.axis_count = kAxes;
  for (auto _ : state) {
    for (int a = 0; a < kAxes; ++a) {
      row.axes[a].setpoint = Setpoint(row.tick, a);
      row.axes[a].actual = row.axes[a].setpoint - 0.123;
      row.axes[a].following_error = 0.123;
    }
    writer.Row(row);
    ++row.tick;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TraceCsvWriterRows)->Arg(1)->Arg(10);

}  // namespace

BENCHMARK_MAIN();
