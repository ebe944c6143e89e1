// Tests of the simulated resonance: the spring load's exact motion, the residual vibration it
// leaves after each move against an independent analytic computation, its physics (a move whose
// acceleration phases last whole periods of the mode rings far less), determinism, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/fakes/spring_load.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/sampled_source.h"
#include "glidepath/host/sim/simulation.h"

namespace glidepath::host {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- The spring load alone ----------------------------------------------------------------

// The free motion of the deflection from (z0, rate0) after t: the closed-form damped oscillation.
struct Deflection {
  double z, rate;
};
Deflection FreeMotion(Deflection from, double w, double zeta, double t) {
  const double sigma = zeta * w, wd = w * std::sqrt(1.0 - zeta * zeta);
  const double c1 = from.z, c2 = (from.rate + sigma * from.z) / wd;
  const double e = std::exp(-sigma * t), c = std::cos(wd * t), s = std::sin(wd * t);
  return {e * (c1 * c + c2 * s), e * ((-sigma * c1 + wd * c2) * c + (-sigma * c2 - wd * c1) * s)};
}

TEST(SpringLoad, FreeResponseIsTheClosedFormDampedOscillation) {
  struct Mode {
    double freq_hz, damping;
    uint32_t tick_hz;
  };
  // Slow and fast, undamped to well damped, and one near the ceiling (25 rad per tick).
  for (const Mode m : {Mode{20, 0.05, 1000}, Mode{3, 0.0, 1000}, Mode{150, 0.5, 1000},
                       Mode{4000, 0.02, 1000}, Mode{20, 0.9, 20000}}) {
    SCOPED_TRACE(std::to_string(m.freq_hz) + " Hz, zeta " + std::to_string(m.damping));
    SpringLoad load(ResonanceSettings{m.freq_hz, m.damping}, m.tick_hz);
    const double x0 = 5.0, v = 2000.0;  // counts, counts/s
    load.Reset(x0);
    const double h = 1.0 / m.tick_hz, w = 2.0 * kPi * m.freq_hz;
    const double amplitude = v / (w * std::sqrt(1.0 - m.damping * m.damping));
    // The carriage sets off at v from rest: the load is left behind at rate -v and rings freely
    // about the moving carriage; then the carriage stops dead, and the rate jumps by +v.
    const int moving = 777, stopped = 3000;
    double largest = 0.0;
    for (int k = 1; k <= moving; ++k) {
      load.AdvanceTick(x0 + v * k * h);
      const Deflection expected = FreeMotion({0.0, -v}, w, m.damping, k * h);
      ASSERT_NEAR(load.deflection(), expected.z, 1e-9 * amplitude) << "tick " << k;
      ASSERT_NEAR(load.deflection_rate(), expected.rate, 1e-9 * v) << "tick " << k;
      largest = std::max(largest, std::fabs(load.deflection()));
    }
    const Deflection at_stop = FreeMotion({0.0, -v}, w, m.damping, moving * h);
    const double x_stop = x0 + v * moving * h;
    for (int k = 1; k <= stopped; ++k) {
      load.AdvanceTick(x_stop);
      const Deflection expected = FreeMotion({at_stop.z, at_stop.rate + v}, w, m.damping, k * h);
      ASSERT_NEAR(load.deflection(), expected.z, 1e-9 * amplitude) << "tick " << k;
      ASSERT_NEAR(load.position(), x_stop + expected.z, 1e-9 * amplitude + 1e-12 * x_stop);
    }
    EXPECT_GT(
        largest,
        1e-3 * amplitude);  // it did ring (sampled at the ticks: 4 kHz is seen 1 tick in 4 periods)
  }
}

TEST(SpringLoad, UndampedModeKeepsItsAmplitude) {
  // zeta 0: energy neither grows nor decays over a minute of ticks (no NaN, no inf).
  SpringLoad load(ResonanceSettings{20.0, 0.0}, 1000);
  load.Reset(0.0);
  load.AdvanceTick(1.0);  // one count in one tick
  double first = 0.0, last = 0.0;
  for (int k = 0; k < 60000; ++k) {
    load.AdvanceTick(1.0);
    const double energy = load.deflection() * load.deflection() +
                          std::pow(load.deflection_rate() / (2 * kPi * 20.0), 2);
    if (k == 0) first = energy;
    last = energy;
  }
  EXPECT_TRUE(std::isfinite(last));
  EXPECT_NEAR(last, first, 1e-9 * first);
}

TEST(SpringLoad, SettleWindowIsEnoughPeriodsForTheEnvelopeAndBounded) {
  // 20 Hz, zeta 0.05: ln 20 / (zeta w) = 0.477 s, within 2 .. 20 periods.
  EXPECT_EQ(ResonanceSettleTicks({20.0, 0.05}, 1000), 477u);
  EXPECT_EQ(ResonanceSettleTicks({20.0, 0.9}, 1000), 100u);   // at least 2 periods
  EXPECT_EQ(ResonanceSettleTicks({20.0, 0.0}, 1000), 1000u);  // at most 20 periods
  EXPECT_EQ(ResonanceSettleTicks({0.2, 0.0}, 1000), 10000u);  // and at most 10 s
  EXPECT_NEAR(MaxResonanceHz(1000), 25.6 * 1000 / (2 * kPi), 1e-9);
}

// ---- The residual vibration of a simulated program ----------------------------------------

// A one-axis program from piecewise-constant accelerations: `phases` (duration s, acceleration
// units/s^2) one after the other, each move followed by a dwell, sampled at `tick_hz`.
struct Phase {
  double duration_s;
  double acceleration;
};
struct OneAxisProgram {
  SimProgram program;
  std::vector<double> samples;  // counts
  std::vector<SimMove> moves;
};

// Position (units) at time t of the motion that starts at rest at 0 and runs through `segments`
// (start time, acceleration), the last one extending for ever.
struct Segment {
  double start_s;
  double acceleration;
};
double PositionAt(const std::vector<Segment>& segments, double t) {
  double x = 0.0, v = 0.0, at = 0.0;
  for (size_t i = 0; i < segments.size() && segments[i].start_s < t; ++i) {
    const double end = i + 1 < segments.size() ? std::min(segments[i + 1].start_s, t) : t;
    const double d = end - segments[i].start_s, a = segments[i].acceleration;
    x += v * d + 0.5 * a * d * d;
    v += a * d;
    at = end;
  }
  return x + v * (t - at);
}

OneAxisProgram MakeProgram(const std::vector<std::vector<Phase>>& moves, double dwell_s,
                           uint32_t tick_hz, double counts_per_unit,
                           std::vector<Segment>* segments_out) {
  OneAxisProgram p;
  p.program.tick_hz = tick_hz;
  p.program.axes = {SimAxis{"x", "mm", counts_per_unit, std::nullopt, 1e6}};
  std::vector<Segment> segments;
  uint64_t tick = 0;
  for (const std::vector<Phase>& phases : moves) {
    SimMove move;
    move.start_tick = tick;
    double t = static_cast<double>(tick) / tick_hz;
    for (const Phase& phase : phases) {
      segments.push_back({t, phase.acceleration});
      t += phase.duration_s;
    }
    segments.push_back({t, 0.0});
    tick += static_cast<uint64_t>(
        std::llround((t - static_cast<double>(move.start_tick) / tick_hz) * tick_hz));
    move.end_tick = tick;
    tick += static_cast<uint64_t>(std::llround(dwell_s * tick_hz));
    move.dwell_end_tick = tick;
    p.moves.push_back(move);
  }
  p.program.program_ticks = tick + 1;
  for (uint64_t k = 0; k <= tick; ++k) {
    p.samples.push_back(counts_per_unit * PositionAt(segments, static_cast<double>(k) / tick_hz));
  }
  if (segments_out) *segments_out = segments;
  return p;
}

struct LoadRun {
  SimReport report;
  std::vector<double> loads;  // per tick
};

LoadRun Simulate(const OneAxisProgram& p, const AxisPlant& plant) {
  SampledSource source(1, p.samples, p.program.tick_hz, {1e9}, 64, p.moves);
  FakeClock clock(p.program.tick_hz);
  PlantConfig plants;
  plants.axes = {plant};
  SimRig rig(p.program, plants);
  struct Loads final : TraceSink {
    void Row(const TraceRow& row) override { values.push_back(row.axes[0].load); }
    std::vector<double> values;
  } loads;
  SimRunOptions options;
  options.sinks.push_back(&loads);
  LoadRun run;
  run.report = RunSimulation(p.program, {}, source, clock, rig, options);
  run.loads = loads.values;
  return run;
}

AxisPlant Stepper(double freq_hz, double damping) {
  AxisPlant plant;
  plant.stepper = true;
  plant.stepper_settings.max_step_hz = 1e9;
  plant.resonance = ResonanceSettings{freq_hz, damping};
  return plant;
}

// The independent computation: the mode's deflection z = y - x under the carriage's
// acceleration, z'' + 2 zeta w z' + w^2 z = -x'', solved in closed form (cos, sin, exp) from
// segment to segment, for a carriage that follows the program one tick late (a stepper's steps
// are spread over the tick after the setpoint arrives).
double AnalyticDeflection(const std::vector<Segment>& segments, double delay_s, double freq_hz,
                          double zeta, double t) {
  const double w = 2.0 * kPi * freq_hz, sigma = zeta * w, wd = w * std::sqrt(1.0 - zeta * zeta);
  double z = 0.0, rate = 0.0;
  for (size_t i = 0; i < segments.size(); ++i) {
    const double start = segments[i].start_s + delay_s;
    if (start >= t) break;
    const double end = i + 1 < segments.size() ? std::min(segments[i + 1].start_s + delay_s, t) : t;
    const double tau = end - start;
    const double rest = -segments[i].acceleration / (w * w);  // where the deflection settles
    const double c1 = z - rest, c2 = (rate + sigma * c1) / wd;
    const double e = std::exp(-sigma * tau), c = std::cos(wd * tau), s = std::sin(wd * tau);
    z = rest + e * (c1 * c + c2 * s);
    rate = e * ((-sigma * c1 + wd * c2) * c + (-sigma * c2 - wd * c1) * s);
  }
  return z;
}

TEST(ResidualVibration, TrapezoidMovesMatchTheAnalyticResponseOfTheMode) {
  const double f = 20.0, zeta = 0.05, cpu = 1000.0;
  const uint32_t hz = 1000;
  // Two trapezoids (accelerating for 0.75 and 1.3 periods: both ring), each with a 0.6 s dwell.
  const std::vector<std::vector<Phase>> moves = {{{0.0375, 4000.0}, {0.1, 0.0}, {0.0375, -4000.0}},
                                                 {{0.065, -3000.0}, {0.05, 0.0}, {0.065, 3000.0}}};
  std::vector<Segment> segments;
  const OneAxisProgram p = MakeProgram(moves, 0.6, hz, cpu, &segments);
  const LoadRun run = Simulate(p, Stepper(f, zeta));
  ASSERT_EQ(run.report.outcome, SimOutcome::kCompleted) << run.report.message;
  const AxisRunSummary& a = run.report.axes[0];
  ASSERT_TRUE(a.has_resonance);
  ASSERT_EQ(a.residual_vibration_per_move.size(), 2u);
  const uint64_t settle = ResonanceSettleTicks({f, zeta}, hz);
  EXPECT_EQ(run.report.settle_ticks, settle);
  for (size_t m = 0; m < 2; ++m) {
    // The row at tick k shows the load after k ticks; the dwell's rows, and after the last move
    // the settle window (from tick program_ticks + 1 on) too.
    double expected = 0.0;
    const uint64_t last =
        m + 1 < 2 ? p.moves[m].dwell_end_tick : p.moves[m].dwell_end_tick + 1 + settle;
    for (uint64_t k = p.moves[m].end_tick + 1; k <= last; ++k) {
      if (m == 1 && k == p.moves[m].dwell_end_tick + 1)
        continue;  // after the last row, before the window
      expected = std::max(
          expected, std::fabs(AnalyticDeflection(segments, 1.0 / hz, f, zeta, k / double(hz))));
    }
    expected *= cpu;
    ASSERT_TRUE(a.residual_vibration_per_move[m].has_value());
    SCOPED_TRACE("move " + std::to_string(m));
    EXPECT_GT(expected, 100.0);  // counts: a real ringing, far above the setpoints' rounding
    EXPECT_NEAR(*a.residual_vibration_per_move[m], expected, 0.01 * expected + 3.0);
  }
  EXPECT_EQ(*a.residual_vibration,
            std::max(*a.residual_vibration_per_move[0], *a.residual_vibration_per_move[1]));
  EXPECT_EQ(*ResidualVibration(p.program, run.report, 0), *a.residual_vibration / cpu);
}

TEST(ResidualVibration, AMoveWhoseAccelerationLastsWholePeriodsRingsFarLess) {
  // 20 mm at 20 Hz, zeta 0.05, with constant acceleration up and down (a triangle of velocity):
  // each half 0.75 period rings hard; each half one whole period leaves the mode almost at rest.
  const double f = 20.0, zeta = 0.05, d = 20.0;
  auto triangle = [&](double duration_s) {
    const double a = 4.0 * d / (duration_s * duration_s);
    return std::vector<std::vector<Phase>>{{{duration_s / 2, a}, {duration_s / 2, -a}}};
  };
  AxisPlant servo;
  servo.servo.natural_hz = 150.0;
  servo.servo.damping = 0.9;
  servo.resonance = ResonanceSettings{f, zeta};
  for (const AxisPlant& plant : {Stepper(f, zeta), servo}) {
    SCOPED_TRACE(plant.stepper ? "stepper" : "servo");
    const LoadRun short_move =
        Simulate(MakeProgram(triangle(1.5 / f), 0.5, 1000, 1000.0, nullptr), plant);
    const LoadRun whole_periods =
        Simulate(MakeProgram(triangle(2.0 / f), 0.5, 1000, 1000.0, nullptr), plant);
    const double ringing = *ResidualVibration(
        MakeProgram(triangle(1.5 / f), 0.5, 1000, 1000.0, nullptr).program, short_move.report, 0);
    const double calm = *whole_periods.report.axes[0].residual_vibration / 1000.0;
    EXPECT_GT(ringing, 0.5);  // mm: measurable
    EXPECT_LT(calm, 0.1 * ringing) << "short " << ringing << " mm, whole periods " << calm << " mm";
  }
}

TEST(ResidualVibration, SameRunSameBits) {
  const OneAxisProgram p =
      MakeProgram({{{0.05, 3000.0}, {0.05, -3000.0}}, {{0.04, -2000.0}, {0.04, 2000.0}}}, 0.3, 1000,
                  500.0, nullptr);
  AxisPlant servo;
  servo.resonance = ResonanceSettings{17.0, 0.03};
  for (const AxisPlant& plant : {Stepper(17.0, 0.03), servo}) {
    const LoadRun a = Simulate(p, plant), b = Simulate(p, plant);
    ASSERT_EQ(a.loads.size(), b.loads.size());
    for (size_t k = 0; k < a.loads.size(); ++k) ASSERT_EQ(a.loads[k], b.loads[k]) << "tick " << k;
    ASSERT_EQ(a.report.axes[0].residual_vibration_per_move.size(), 2u);
    for (size_t m = 0; m < 2; ++m) {
      EXPECT_EQ(*a.report.axes[0].residual_vibration_per_move[m],
                *b.report.axes[0].residual_vibration_per_move[m]);
    }
  }
}

// The loads' bits, hashed: pinned, so that a machine (aarch64 under qemu, another compiler's
// libm) that stepped the mode differently by one ulp anywhere would fail here.
uint64_t LoadBitsHash(const LoadRun& run) {
  Fnv1a64 hash;
  auto add = [&](double value) {
    uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    uint8_t bytes[8];
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<uint8_t>(bits >> (8 * i));
    hash.Update(bytes, 8);
  };
  for (double load : run.loads) add(load);
  for (const std::optional<double>& peak : run.report.axes[0].residual_vibration_per_move)
    add(peak.value_or(-1.0));
  return hash.value();
}

TEST(ResidualVibration, TheSameBitsOnEveryMachine) {
  const OneAxisProgram p =
      MakeProgram({{{0.05, 3000.0}, {0.05, -3000.0}}, {{0.04, -2000.0}, {0.04, 2000.0}}}, 0.3, 1000,
                  500.0, nullptr);
  AxisPlant servo;
  servo.resonance = ResonanceSettings{17.0, 0.03};
  char text[2][24];
  std::snprintf(text[0], sizeof text[0], "%016llx",
                static_cast<unsigned long long>(LoadBitsHash(Simulate(p, Stepper(17.0, 0.03)))));
  std::snprintf(text[1], sizeof text[1], "%016llx",
                static_cast<unsigned long long>(LoadBitsHash(Simulate(p, servo))));
  EXPECT_STREQ(text[0], "6553af38868aa37c");
  EXPECT_STREQ(text[1], "cfba135309c2ab0b");
}

TEST(ResidualVibration, AMoveWithoutADwellBeforeTheNextHasNone) {
  // Two moves back to back: the first has no settled tick before the second starts (null); the
  // last is watched after the program.
  const OneAxisProgram p =
      MakeProgram({{{0.05, 3000.0}, {0.05, -3000.0}}, {{0.05, -3000.0}, {0.05, 3000.0}}}, 0.0, 1000,
                  500.0, nullptr);
  const LoadRun run = Simulate(p, Stepper(20.0, 0.05));
  const AxisRunSummary& a = run.report.axes[0];
  ASSERT_EQ(a.residual_vibration_per_move.size(), 2u);
  // The same through SimulateOnFakes (no sinks of its own: the meter still runs).
  SampledSource source(1, p.samples, p.program.tick_hz, {1e9}, 64, p.moves);
  PlantConfig plants;
  plants.axes = {Stepper(20.0, 0.05)};
  const SimReport quiet = SimulateOnFakes(p.program, plants, source);
  EXPECT_EQ(quiet.axes[0].residual_vibration_per_move, a.residual_vibration_per_move);
  EXPECT_FALSE(a.residual_vibration_per_move[0].has_value());
  ASSERT_TRUE(a.residual_vibration_per_move[1].has_value());
  EXPECT_GT(*a.residual_vibration_per_move[1], 0.0);
  EXPECT_EQ(a.residual_vibration, a.residual_vibration_per_move[1]);
}

TEST(ResidualVibration, AxesWithoutAResonanceReportNone) {
  const OneAxisProgram p =
      MakeProgram({{{0.05, 3000.0}, {0.05, -3000.0}}}, 0.2, 1000, 500.0, nullptr);
  const LoadRun run = Simulate(p, AxisPlant{});
  EXPECT_FALSE(run.report.axes[0].has_resonance);
  EXPECT_TRUE(run.report.axes[0].residual_vibration_per_move.empty());
  EXPECT_FALSE(ResidualVibration(p.program, run.report, 0).has_value());
  EXPECT_EQ(run.report.settle_ticks, 0u);
}

// ---- The scenario key ---------------------------------------------------------------------

SimProgram TwoAxes() {
  SimProgram program;
  program.tick_hz = 1000;
  program.axes = {SimAxis{"slide", "mm", 80.0, 250.0, 1500.0},
                  SimAxis{"pan", "deg", 100.0, 90.0, 360.0}};
  program.program_ticks = 1001;
  return program;
}

std::string ResonanceError(const std::string& sim, std::string* message = nullptr) {
  try {
    const nlohmann::json json = nlohmann::json::parse(sim);
    ParsePlantConfig(&json, "s.json", TwoAxes());
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "s.json");
    if (message) *message = e.message();
    return e.pointer();
  }
  return "no error";
}

TEST(PlantConfig, ResonanceIsReadPerAxisOnServosAndSteppers) {
  const nlohmann::json sim = nlohmann::json::parse(R"({"stepper_axes": ["slide"],
    "axes": {"slide": {"max_step_hz": 50000, "resonance": {"freq_hz": 20, "damping": 0.05}},
             "pan": {"resonance": {"freq_hz": 8}}}})");
  const PlantConfig plants = ParsePlantConfig(&sim, "s.json", TwoAxes());
  ASSERT_TRUE(plants.axes[0].resonance && plants.axes[1].resonance);
  EXPECT_EQ(plants.axes[0].resonance->freq_hz, 20.0);
  EXPECT_EQ(plants.axes[0].resonance->damping, 0.05);
  EXPECT_EQ(plants.axes[1].resonance->freq_hz, 8.0);
  EXPECT_EQ(plants.axes[1].resonance->damping, 0.1);  // the default, as a shaper's damping_ratio
  EXPECT_FALSE(ParsePlantConfig(nullptr, "s.json", TwoAxes()).axes[0].resonance);
}

TEST(PlantConfig, BadResonanceNamesItsPointer) {
  std::string message;
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": 20}}})"), "/sim/axes/pan/resonance");
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {}}}})"),
            "/sim/axes/pan/resonance");  // freq_hz missing
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {"freq_hz": 0}}}})"),
            "/sim/axes/pan/resonance/freq_hz");
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {"freq_hz": -5}}}})"),
            "/sim/axes/pan/resonance/freq_hz");
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {"freq_hz": "high"}}}})"),
            "/sim/axes/pan/resonance/freq_hz");
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {"freq_hz": 1e12}}}})", &message),
            "/sim/axes/pan/resonance/freq_hz");
  EXPECT_NE(message.find("outside 0.2 .. 4074"), std::string::npos) << message;
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {"freq_hz": 0.1}}}})"),
            "/sim/axes/pan/resonance/freq_hz");
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {"freq_hz": 20, "damping": 1}}}})",
                           &message),
            "/sim/axes/pan/resonance/damping");
  EXPECT_NE(message.find("[0, 1)"), std::string::npos) << message;
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {"freq_hz": 20, "damping": -0.1}}}})"),
            "/sim/axes/pan/resonance/damping");
  EXPECT_EQ(ResonanceError(R"({"axes": {"pan": {"resonance": {"freq_hz": 20, "zeta": 0.1}}}})"),
            "/sim/axes/pan/resonance/zeta");
  EXPECT_EQ(
      ResonanceError(
          R"({"stepper_axes": ["slide"], "axes": {"slide": {"resonance": {"freq_hz": 5000}}}})"),
      "/sim/axes/slide/resonance/freq_hz");
  // Only per axis: a mount's mode is one axis's.
  EXPECT_EQ(ResonanceError(R"({"servo": {"resonance": {"freq_hz": 20}}})"), "/sim/servo/resonance");
  // The ceiling scales with the tick rate: 5000 Hz is fine at 2 kHz ticks' ceiling of 8149 Hz.
  SimProgram fast = TwoAxes();
  fast.tick_hz = 2000;
  const nlohmann::json ok =
      nlohmann::json::parse(R"({"axes": {"pan": {"resonance": {"freq_hz": 5000, "damping": 0}}}})");
  EXPECT_EQ(ParsePlantConfig(&ok, "s.json", fast).axes[1].resonance->freq_hz, 5000.0);
}

}  // namespace
}  // namespace glidepath::host
