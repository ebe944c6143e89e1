// modbus_bench: setpoint writes per second over Modbus TCP on loopback, 1 and 4 axes.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "fake_modbus_drive.h"
#include "glidepath/drivers/modbus/modbus_driver.h"
#include "modbus_test_maps.h"

namespace glidepath::drivers::testing {
namespace {

// state.range(0): axes; range(1): slaves they are spread over; range(2): poll status every send?
void BM_ModbusTcpWrite(benchmark::State& state) {
  const int axes = static_cast<int>(state.range(0));
  const int slaves = static_cast<int>(state.range(1));
  const bool poll = state.range(2) != 0;
  std::vector<FakeSlave> fake_slaves(static_cast<size_t>(slaves));
  nlohmann::json axis_json = nlohmann::json::array();
  for (int a = 0; a < axes; ++a) {
    const int slave = a % slaves;
    const size_t k = static_cast<size_t>(a / slaves);
    fake_slaves[static_cast<size_t>(slave)].id = slave + 1;
    fake_slaves[static_cast<size_t>(slave)].axes.push_back(FakeAxisAt(k));
    axis_json.push_back(AxisJson("a" + std::to_string(a), slave + 1, k));
  }
  auto fake = FakeModbusDrive::StartTcp(fake_slaves);
  nlohmann::json json = TcpMap(fake->port(), axis_json);
  json["link"]["send_every_ticks"] = 1;
  json["link"]["status_every_sends"] = poll ? 1 : 100000;
  // A benchmark measures; it does not fail on a shared machine's scheduling hiccup.
  json["link"]["response_timeout_ms"] = 2000;
  ModbusDriver driver(ParseModbusMap(json, "bench.json"), 1000);
  if (!driver.Open().ok()) {
    state.SkipWithError(driver.fault()->Message().c_str());
    return;
  }
  std::vector<AxisSetpoint> tick(static_cast<size_t>(axes));
  uint64_t t = 0;
  for (auto _ : state) {
    for (AxisSetpoint& a : tick) a.position = static_cast<int32_t>(t % 100000);
    if (!driver.Write(t++, Span<const AxisSetpoint>(tick.data(), tick.size())).ok()) {
      state.SkipWithError(driver.fault()->Message().c_str());
      break;
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(t));  // setpoint writes (ticks) per second
  state.counters["requests_per_write"] =
      static_cast<double>(driver.counters().requests) / static_cast<double>(t == 0 ? 1 : t);
}

BENCHMARK(BM_ModbusTcpWrite)
    ->ArgNames({"axes", "slaves", "poll"})
    ->Args({1, 1, 0})
    ->Args({1, 1, 1})
    ->Args({4, 1, 0})
    ->Args({4, 1, 1})
    ->Args({4, 4, 0})
    ->Args({4, 4, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace glidepath::drivers::testing

BENCHMARK_MAIN();
