// optimal_bench: planning (and certifying) chains of short "optimal" segments with blends, per
// segment and per second of motion, with the process's peak RSS.
//   chains of 100 and 10^4 segments in random directions, 0.02 to 2 mm long, 3 axes
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"

namespace {

using namespace glidepath::host;
using nlohmann::json;

// `segments` one-segment polyline moves, each "optimal" with a 0.01 mm blend; deterministic.
std::string ChainScenario(int segments) {
  uint64_t state = 424242;
  auto next = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  json moves = json::array();
  double at[3] = {0, 0, 0};
  for (int k = 0; k < segments; ++k) {
    const double length = 0.02 + 1.98 * next();
    const double z = 2 * next() - 1, angle = 2 * M_PI * next(), r = std::sqrt(1 - z * z);
    const double to[3] = {at[0] + length * r * std::cos(angle), at[1] + length * r * std::sin(angle), at[2] + length * z};
    moves.push_back({{"path", {{"type", "polyline"}, {"points", {{at[0], at[1], at[2]}, {to[0], to[1], to[2]}}}}},
                     {"profile", {{"type", "optimal"}}},
                     {"blend", 0.01}});
    for (int a = 0; a < 3; ++a) at[a] = to[a];
  }
  json axes = json::array();
  for (const char* name : {"x", "y", "z"}) {
    axes.push_back({{"name", name}, {"unit", "mm"}, {"counts_per_unit", 1000}, {"v_max", 200}, {"a_max", 2000}});
  }
  return json{{"tick_hz", 1000}, {"axes", axes}, {"moves", moves}}.dump();
}

double PeakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void BM_PlanOptimalChain(benchmark::State& state) {
  const int segments = static_cast<int>(state.range(0));
  const std::string text = ChainScenario(segments);
  double motion_s = 0;
  for (auto _ : state) {
    const Program program = PlanScenario(ParseScenario(text, "chain.json"));
    motion_s = program.duration_s();
    benchmark::DoNotOptimize(program.blob.data());
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["segments_per_s"] = benchmark::Counter(segments * runs, benchmark::Counter::kIsRate);
  state.counters["motion_s_per_s"] = benchmark::Counter(motion_s * runs, benchmark::Counter::kIsRate);
  state.counters["motion_s"] = motion_s;
  state.counters["peak_rss_MiB"] = PeakRssMiB();
}
BENCHMARK(BM_PlanOptimalChain)->Arg(100)->Arg(10000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
