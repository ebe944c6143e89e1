// pipeline_bench: the whole core pipeline (plan blob -> planner stage -> queue -> interpolator) in
// axis-ticks per second, beside a baseline that evaluates C(u(L s(tau))) directly in double every
// tick (profile, arc-length table lookup, Newton, Horner); and the host's plan + certify.
//   pipeline_bench                         the benchmarks
//   pipeline_bench --write-one-hour FILE   writes the one-hour six-axis 1 kHz scenario to FILE
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/planner/plan_runner.h"

namespace {

using namespace glidepath;
using namespace glidepath::host;
using nlohmann::json;

// Six axes along a Catmull-Rom curve through `points` random-walk points, `moves` moves of
// `seconds` each with an ease profile; deterministic.
json SixAxisScenario(int moves, double seconds, int points_per_move) {
  json axes = json::array();
  const char* names[] = {"x", "y", "z", "a", "b", "c"};
  for (int a = 0; a < 6; ++a) {
    axes.push_back({{"name", names[a]}, {"unit", a < 3 ? "mm" : "deg"}, {"counts_per_unit", a < 3 ? 100 : 50}});
  }
  uint64_t state = 12345;
  auto next = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  std::vector<double> at(6, 0.0);
  json move_list = json::array();
  for (int m = 0; m < moves; ++m) {
    json points = json::array({at});
    for (int p = 0; p < points_per_move; ++p) {
      for (int a = 0; a < 6; ++a) at[a] = std::clamp(at[a] + 40 * (next() - 0.5), -400.0, 400.0);
      points.push_back(at);
    }
    move_list.push_back({{"path", {{"type", "catmull-rom"}, {"points", points}}},
                         {"profile", {{"type", "ease"}, {"k1", 0.2}, {"k2", 0.8}, {"duration_s", seconds}}}});
  }
  return {{"tick_hz", 1000}, {"axes", axes}, {"moves", move_list}};
}

const Program& BenchProgram() {
  static const Program* program = [] {
    // The first four moves of the one-hour program below: 40 s, 40,001 ticks.
    static const Scenario scenario = ParseScenario(SixAxisScenario(4, 10.0, 5).dump(), "bench.json");
    return new Program(PlanScenario(scenario));
  }();
  return *program;
}

using BenchRunner = PlanRunner<6, 32>;

// The core pipeline: load (validate) the blob, then per tick plan ahead and interpolate.
void BM_CorePipeline(benchmark::State& state) {
  const Program& program = BenchProgram();
  auto runner = std::make_unique<BenchRunner>();
  AxisSetpoint out[6];
  uint64_t ticks = 0;
  for (auto _ : state) {
    if (!runner->Load(Span<const uint8_t>(program.blob.data(), program.blob.size())).ok()) state.SkipWithError("load");
    const uint64_t last = runner->last_tick();
    for (uint64_t t = 0; t <= last; ++t) {
      if (!runner->Fill().ok()) state.SkipWithError("fill");
      runner->Tick(Span<AxisSetpoint>(out, 6));
    }
    benchmark::DoNotOptimize(out[0].position);
    ticks += last + 1;
  }
  state.SetItemsProcessed(static_cast<int64_t>(ticks * 6));
  state.counters["axis_ticks_per_s"] = benchmark::Counter(static_cast<double>(ticks * 6), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CorePipeline)->Unit(benchmark::kMillisecond);

// The baseline: every tick from scratch in double, C(u(L s(tau))), the way the seed describes it.
void BM_DirectDouble(benchmark::State& state) {
  const Program& program = BenchProgram();
  uint64_t ticks = 0;
  double sink = 0;
  for (auto _ : state) {
    for (const PlannedMove& move : program.moves) {
      const double length = move.table->length();
      for (uint32_t j = 0; j <= move.ticks; ++j) {
        const double s = move.profile->Evaluate(static_cast<double>(j) / move.ticks).s;  // profile
        const ChainParam at = move.table->ParamAt(length * s);  // table lookup, Newton on LENGTH
        const Point p = move.path->Position(at);                 // Horner
        for (int a = 0; a < 6; ++a) sink += std::round(p[a] * program.counts_per_unit[a]);
      }
      ticks += move.ticks + 1;
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<int64_t>(ticks * 6));
  state.counters["axis_ticks_per_s"] = benchmark::Counter(static_cast<double>(ticks * 6), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DirectDouble)->Unit(benchmark::kMillisecond);

// The host side for the same program: plan, segment and certify (a reference pass per tick).
void BM_HostPlanAndCertify(benchmark::State& state) {
  const Scenario scenario = ParseScenario(SixAxisScenario(4, 10.0, 5).dump(), "bench.json");
  uint64_t ticks = 0;
  for (auto _ : state) {
    const Program program = PlanScenario(scenario);
    ticks += program.last_tick + 1;
  }
  state.counters["ticks_per_s"] = benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HostPlanAndCertify)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--write-one-hour") == 0) {
    // 360 moves of 10 s through 5 Catmull-Rom points each: one hour at 1 kHz, six axes.
    std::ofstream(argv[2]) << SixAxisScenario(360, 10.0, 5).dump(1) << "\n";
    std::printf("wrote %s\n", argv[2]);
    return 0;
  }
  BenchProgram();  // plan once up front, so that no benchmark (or profile of one) includes it
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
