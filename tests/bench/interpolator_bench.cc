// Interpolator::Tick() for 1, 3, 6 and 8 axes beside direct Horner evaluation in double.
//
// Time:         build/release/tests/bench/interpolator_bench
// Instructions: toolchain/callgrind_tick.sh (runs this binary's --probe mode under callgrind)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "glidepath/interpolator/interpolator.h"

namespace glidepath {
namespace {

using Interp = Interpolator<kDefaultMaxAxes, 16>;
using Seg = Interp::SegmentType;

constexpr uint32_t kTicksPerSegment = 256;  // a planner-sized segment
constexpr int kSegmentsPerLoop = 64;

// A closed loop of segments: random Hermite hops around the origin, then one exact one-tick
// segment back to the start, so the pool can be replayed for ever.
std::vector<Seg> MakeLoop(int axes) {
  std::mt19937_64 rng(81001);
  std::vector<Seg> loop;
  PositionQ32_32 end[kDefaultMaxAxes] = {};
  for (int i = 0; i < kSegmentsPerLoop; ++i) {
    Seg s;
    s.ticks = kTicksPerSegment;
    s.axis_count = static_cast<uint8_t>(axes);
    for (int a = 0; a < axes; ++a) {
      const bool home = i == kSegmentsPerLoop - 1;
      const int64_t target = home ? 0 : static_cast<int64_t>(rng() % (uint64_t{1} << 46)) - (int64_t{1} << 45);
      const int64_t v0 = static_cast<int64_t>(rng() % (uint64_t{1} << 37)) - (int64_t{1} << 36);
      const int64_t v1 = home ? 0 : static_cast<int64_t>(rng() % (uint64_t{1} << 37)) - (int64_t{1} << 36);
      s.axes[a] = *AxisCubic::FromHermite(end[a], VelocityQ32_32::FromRaw(i == 0 ? 0 : v0),
                                          PositionQ32_32::FromRaw(target), VelocityQ32_32::FromRaw(v1), s.ticks);
      end[a] = s.axes[a].end_position();
    }
    loop.push_back(s);
  }
  Seg close;
  close.ticks = 1;
  close.axis_count = static_cast<uint8_t>(axes);
  for (int a = 0; a < axes; ++a) {
    close.axes[a] = *AxisCubic::FromDifferences(end[a], -end[a].raw(), 0, 0, 1);
  }
  loop.push_back(close);
  return loop;
}

// Keeps an interpolator supplied from a replayed loop, outside the measured Tick().
struct Rig {
  explicit Rig(int axes) : loop(MakeLoop(axes)), axes(axes) {
    PositionQ32_32 start[kDefaultMaxAxes] = {};
    if (!interp.Reset(Span<const PositionQ32_32>(start, static_cast<size_t>(axes))).ok()) std::abort();
    Refill();
  }
  void Refill() {
    while (interp.free_slots() > 0) {
      if (!interp.TryPush(loop[next]).ok()) std::abort();
      next = (next + 1) % loop.size();
    }
  }
  std::vector<Seg> loop;
  int axes;
  size_t next = 0;
  Interp interp;
};

// The measured call, kept out of line so that callgrind can count it alone.
__attribute__((noinline)) RunState TickOnce(Interp& interp, Span<AxisSetpoint> out) {
  return interp.Tick(out);
}

void BM_InterpolatorTick(benchmark::State& state) {
  const int axes = static_cast<int>(state.range(0));
  static Rig* rig = nullptr;  // large: keep it off the stack
  delete rig;
  rig = new Rig(axes);
  AxisSetpoint out[kDefaultMaxAxes];
  const Span<AxisSetpoint> span(out, static_cast<size_t>(axes));
  uint32_t until_refill = 8 * kTicksPerSegment;
  for (auto _ : state) {
    benchmark::DoNotOptimize(TickOnce(rig->interp, span));
    benchmark::ClobberMemory();
    if (--until_refill == 0) {
      rig->Refill();
      until_refill = 8 * kTicksPerSegment;
    }
  }
  if (rig->interp.underrun_ticks() != 0) state.SkipWithError("underrun");
  state.counters["ns_per_axis_tick"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * axes, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The baseline: the same polynomials in power basis, evaluated from scratch every tick with
// Horner's rule in double (position and derivative), rounded to the same output format.
struct HornerAxis {
  double a0, a1, a2, a3;  // counts: P(k) = a0 + a1 k + a2 k^2 + a3 k^3
};

int32_t RoundToInt32(double x) { return static_cast<int32_t>(x + (x < 0 ? -0.5 : 0.5)); }

std::vector<std::vector<HornerAxis>> ToHorner(const std::vector<Seg>& loop, int axes) {
  std::vector<std::vector<HornerAxis>> out;
  for (const Seg& s : loop) {
    std::vector<HornerAxis> seg;
    for (int a = 0; a < axes; ++a) {
      const AxisCubic& c = s.axes[a];
      const double scale = 1.0 / 4294967296.0;
      const double d1 = static_cast<double>(c.d1()) * scale, d2 = static_cast<double>(c.d2()) * scale;
      const double d3 = static_cast<double>(c.d3()) * scale;
      seg.push_back({static_cast<double>(c.start_position().raw()) * scale, d1 - d2 / 2 + d3 / 3,
                     (d2 - d3) / 2, d3 / 6});
    }
    out.push_back(seg);
  }
  return out;
}

__attribute__((noinline)) void HornerTick(const HornerAxis* axes, int n, double k, AxisSetpoint* out) {
  for (int a = 0; a < n; ++a) {
    const HornerAxis& c = axes[a];
    const double p = ((c.a3 * k + c.a2) * k + c.a1) * k + c.a0;
    const double v = (3 * c.a3 * k + 2 * c.a2) * k + c.a1;
    out[a].position = RoundToInt32(p);
    out[a].velocity = VelocityQ16_16::FromRaw(RoundToInt32(v * 65536.0));
  }
}

void BM_HornerDouble(benchmark::State& state) {
  const int axes = static_cast<int>(state.range(0));
  const std::vector<Seg> loop = MakeLoop(axes);
  const std::vector<std::vector<HornerAxis>> horner = ToHorner(loop, axes);
  AxisSetpoint out[kDefaultMaxAxes];
  size_t segment = 0;
  uint32_t k = 0;
  for (auto _ : state) {
    if (k == loop[segment].ticks) {
      k = 0;
      segment = (segment + 1) % loop.size();
    }
    ++k;
    HornerTick(horner[segment].data(), axes, static_cast<double>(k), out);
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_axis_tick"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * axes, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_InterpolatorTick)->Arg(1)->Arg(3)->Arg(6)->Arg(8);
BENCHMARK(BM_HornerDouble)->Arg(1)->Arg(3)->Arg(6)->Arg(8);

// --probe AXES TICKS: runs TICKS ticks through TickOnce and nothing else of note, for callgrind.
int Probe(int axes, long ticks) {
  static Rig rig(axes);
  AxisSetpoint out[kDefaultMaxAxes];
  const Span<AxisSetpoint> span(out, static_cast<size_t>(axes));
  int64_t checksum = 0;
  for (long t = 0; t < ticks; ++t) {
    if (TickOnce(rig.interp, span) != RunState::kMoving) return 1;
    checksum += out[0].position;
    if (t % 1024 == 1023) rig.Refill();
  }
  std::printf("probe: %d axes, %ld ticks, checksum %lld\n", axes, ticks, static_cast<long long>(checksum));
  return 0;
}

}  // namespace
}  // namespace glidepath

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--probe") == 0) {
    return glidepath::Probe(std::atoi(argv[2]), std::atol(argv[3]));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
