// Input shapers (host_sim/shaping): the impulses against their closed forms and their defining
// property, and the shaped reference of planned programs against a sum computed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "glidepath/common/input_error.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/shaped_program.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/shaping/shaped_fit.h"
#include "glidepath/host/shaping/shaped_reference.h"
#include "glidepath/host/shaping/shaper.h"

namespace glidepath::host {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDampings[] = {0.0, 0.05, 0.1, 0.3};

Shaper Make(ShaperType type, double freq_hz, double damping) { return MakeShaper({type, freq_hz, damping}); }

TEST(Shaper, ZvIsTheClosedForm) {
  for (const double zeta : kDampings) {
    const Shaper zv = Make(ShaperType::kZv, 40, zeta);
    const double root = std::sqrt(1 - zeta * zeta);
    const double k = std::exp(-zeta * kPi / root);
    const double damped_period = 1 / (40 * root);
    ASSERT_EQ(zv.amplitudes.size(), 2u);
    EXPECT_DOUBLE_EQ(zv.amplitudes[1] / zv.amplitudes[0], k);
    EXPECT_DOUBLE_EQ(zv.amplitudes[0] / zv.AmplitudeSum(), 1 / (1 + k));
    EXPECT_EQ(zv.times_s[0], 0.0);
    EXPECT_DOUBLE_EQ(zv.times_s[1], damped_period / 2);
    EXPECT_DOUBLE_EQ(zv.duration_s(), damped_period / 2);
  }
}

TEST(Shaper, ZvdIsTheClosedForm) {
  const double zeta = 0.1, root = std::sqrt(1 - zeta * zeta), k = std::exp(-zeta * kPi / root);
  const Shaper zvd = Make(ShaperType::kZvd, 25, zeta);
  ASSERT_EQ(zvd.amplitudes.size(), 3u);
  EXPECT_DOUBLE_EQ(zvd.amplitudes[1] / zvd.amplitudes[0], 2 * k);
  EXPECT_DOUBLE_EQ(zvd.amplitudes[2] / zvd.amplitudes[0], k * k);
  EXPECT_DOUBLE_EQ(zvd.times_s[2], 1 / (25 * root));
  EXPECT_DOUBLE_EQ(zvd.times_s[1], zvd.times_s[2] / 2);
}

// Zero-vibration shapers cancel the mode they are tuned to, damped or not.
TEST(Shaper, ZeroVibrationShapersCancelTheirMode) {
  for (const ShaperType type : {ShaperType::kZv, ShaperType::kMzv, ShaperType::kZvd}) {
    for (const double zeta : kDampings) {
      for (const double freq : {5.0, 20.0, 60.0}) {
        EXPECT_LT(ResidualVibration(Make(type, freq, zeta), freq, zeta), 1e-12)
            << ShaperTypeName(type) << " zeta " << zeta << " at " << freq << " Hz";
      }
    }
  }
  // ... and nothing else: 20 % off, a ZV leaves a third of the vibration.
  EXPECT_GT(ResidualVibration(Make(ShaperType::kZv, 20, 0.05), 16, 0.05), 0.25);
  EXPECT_GT(ResidualVibration(Make(ShaperType::kZv, 20, 0.05), 24, 0.05), 0.25);
}

// The EI family allows 5 % at its humps and buys a wide band with it. The amplitudes and times
// are curve fits in the damping ratio, accurate to about half a percentage point of vibration.
TEST(Shaper, ExtraInsensitiveShapersHoldTheirToleranceOverTheirBand) {
  struct Band {
    ShaperType type;
    double half_width;     // relative to the design frequency
    double worst_allowed;  // over the band: the 5 % tolerance plus the fit's error
  };
  const Band bands[] = {{ShaperType::kEi, 0.20, 0.052}, {ShaperType::kTwoHumpEi, 0.35, 0.054},
                        {ShaperType::kThreeHumpEi, 0.45, 0.056}};
  for (const Band& band : bands) {
    for (const double zeta : {0.0, 0.05, 0.1}) {
      const Shaper shaper = Make(band.type, 30, zeta);
      EXPECT_NEAR(shaper.AmplitudeSum(), 1.0, 1e-3);
      double worst = 0;
      for (int k = 0; k <= 400; ++k) {
        const double ratio = 1 - band.half_width + 2 * band.half_width * k / 400.0;
        worst = std::max(worst, ResidualVibration(shaper, 30 * ratio, zeta));
      }
      EXPECT_LE(worst, band.worst_allowed) << ShaperTypeName(band.type) << " zeta " << zeta;
      EXPECT_GT(worst, 0.045) << "the humps reach the tolerance";
      const double at_design = ResidualVibration(shaper, 30, zeta);
      if (band.type == ShaperType::kTwoHumpEi) {
        EXPECT_LT(at_design, 0.004) << "two humps: the design frequency lies between them, near a zero";
      } else {
        EXPECT_NEAR(at_design, kEiVibrationTolerance, 0.0015) << ShaperTypeName(band.type) << " zeta " << zeta;
      }
    }
  }
}

TEST(Shaper, TimesAscendFromZeroAndNamesRoundTrip) {
  for (const ShaperType type : kShaperTypes) {
    EXPECT_EQ(ShaperTypeFromName(ShaperTypeName(type)), type);
    const Shaper shaper = Make(type, 10, 0.1);
    ASSERT_EQ(shaper.amplitudes.size(), shaper.times_s.size());
    EXPECT_EQ(shaper.times_s.front(), 0.0);
    EXPECT_TRUE(std::is_sorted(shaper.times_s.begin(), shaper.times_s.end()));
    for (const double a : shaper.amplitudes) EXPECT_GT(a, 0);
  }
  EXPECT_FALSE(ShaperTypeFromName("zvdd"));
  EXPECT_THROW(Make(ShaperType::kZv, 0, 0.1), std::invalid_argument);
  EXPECT_THROW(Make(ShaperType::kZv, 10, 1.0), std::invalid_argument);
  EXPECT_THROW(Make(ShaperType::kZv, 10, -0.01), std::invalid_argument);
}

// A two-axis curved program: a bezier out (eased), a dwell, a polyline back (trapezoid, fitted).
const char* const kCurvedScenario = R"({
  "tick_hz": 1000,
  "axes": [{"name": "x", "unit": "mm", "counts_per_unit": 100, "v_max": 400, "a_max": 4000},
           {"name": "y", "unit": "mm", "counts_per_unit": 100, "v_max": 400, "a_max": 4000},
           {"name": "z", "unit": "mm", "counts_per_unit": 100}],
  "moves": [
    {"path": {"type": "bezier", "points": [[0, 0, 0], [40, 0, 5], [60, 30, 5], [100, 40, 10]]},
     "profile": {"type": "ease", "k1": 0.2, "k2": 0.8, "duration_s": 0.6}, "dwell_s": 0.01},
    {"path": {"type": "polyline", "points": [[100, 40, 10], [30, 80, 0], [0, 0, 0]]},
     "profile": {"type": "trapezoid", "v_max": 300, "a_max": 3000, "fit": true}}]})";

// x(t) of the program, found here by walking its moves (independently of ProgramTimeline).
Point ProgramPositionAt(const Program& program, double tick) {
  const PlannedMove* current = &program.moves.front();
  for (const PlannedMove& move : program.moves) {
    if (static_cast<double>(move.start_tick) <= tick) current = &move;
  }
  const double tau = (tick - static_cast<double>(current->start_tick)) / current->ticks;
  return current->reference->At(std::clamp(tau, 0.0, 1.0)).position;
}

// The setpoint of every shaped axis equals sum A_i x(t - T_i) / sum A_i, for each shaper type.
TEST(ShapedReference, IsTheImpulseSumOfTheProgramOnCurvedMoves) {
  const Program program = PlanScenario(ParseScenario(kCurvedScenario, "curved.json"));
  for (const ShaperType type : kShaperTypes) {
    const std::vector<std::optional<ShaperSpec>> specs = {ShaperSpec{type, 18, 0.1}, ShaperSpec{type, 31, 0.0}, std::nullopt};
    const ShapedProgram shaped = ShapeProgram(program, specs);
    const Shaper on_x = MakeShaper(*specs[0]), on_y = MakeShaper(*specs[1]);
    const double hz = program.tick_hz;
    EXPECT_EQ(shaped.reference->last_tick(), program.last_tick + static_cast<uint64_t>(std::ceil(
                                                                       std::max(on_x.duration_s(), on_y.duration_s()) * hz)));
    for (double tick = 0; tick <= static_cast<double>(shaped.reference->last_tick()); tick += 13.25) {
      const Point got = shaped.reference->PositionAtTick(tick);
      double x = 0, y = 0;
      for (std::size_t i = 0; i < on_x.amplitudes.size(); ++i) {
        x += on_x.amplitudes[i] * ProgramPositionAt(program, tick - on_x.times_s[i] * hz)[0];
      }
      for (std::size_t i = 0; i < on_y.amplitudes.size(); ++i) {
        y += on_y.amplitudes[i] * ProgramPositionAt(program, tick - on_y.times_s[i] * hz)[1];
      }
      // Within a thousandth of a count of 0.01 mm: far inside the certifier's bound.
      ASSERT_NEAR(got[0], x / on_x.AmplitudeSum(), 1e-5) << ShaperTypeName(type) << " tick " << tick;
      ASSERT_NEAR(got[1], y / on_y.AmplitudeSum(), 1e-5) << ShaperTypeName(type) << " tick " << tick;
      ASSERT_EQ(got[2], ProgramPositionAt(program, tick)[2]) << "an axis without a shaper is unchanged";
    }
    // Causal: at rest on the start through tick 0, on the end from the last tick on.
    const Point start = shaped.reference->PositionAtTick(0), end = shaped.reference->PositionAtTick(
                                                                      static_cast<double>(shaped.reference->last_tick()));
    EXPECT_EQ(start[0], 0.0);
    EXPECT_EQ(start[1], 0.0);
    EXPECT_NEAR(end[0], 0.0, 1e-9);
    EXPECT_NEAR(end[1], 0.0, 1e-9);
    // A convex combination of the reference: never a larger acceleration; T_n added.
    for (std::size_t a = 0; a < 2; ++a) {
      const AxisShapingFigures& f = shaped.figures[a];
      EXPECT_DOUBLE_EQ(f.added_duration_s, (a == 0 ? on_x : on_y).duration_s());
      EXPECT_GT(f.peak_acceleration_shaped, 0);
      EXPECT_LE(f.peak_acceleration_shaped, f.peak_acceleration * (1 + 1e-9)) << ShaperTypeName(type);
    }
    EXPECT_EQ(shaped.figures[2].added_duration_s, 0.0);
    EXPECT_EQ(shaped.figures[2].peak_acceleration_shaped, shaped.figures[2].peak_acceleration);
  }
}

// The core's own Hermite segments, fitted to the shaped reference: every rounded setpoint within
// 0.5 + tolerance_counts of sum A_i x(t - T_i) / sum A_i computed here, for each shaper type.
TEST(ShapedFit, TheCoresSegmentsFollowTheImpulseSumOnCurvedMoves) {
  const Program program = PlanScenario(ParseScenario(kCurvedScenario, "curved.json"));
  const double bound = 0.5 + program.tolerance_counts;
  for (const ShaperType type : kShaperTypes) {
    const std::vector<std::optional<ShaperSpec>> specs = {ShaperSpec{type, 18, 0.1}, ShaperSpec{type, 31, 0.0}, std::nullopt};
    const ShapedProgram shaped = ShapeProgram(program, specs);
    const ShapedFit fitted = FitShapedReference(*shaped.reference, program.counts_per_unit, bound);
    const std::vector<ShapedAxisFit>& fits = fitted.axes;
    ASSERT_EQ(fits.size(), 3u);
    uint64_t run_ticks = 0;
    for (const PlanRun& run : fitted.runs) run_ticks += uint64_t{run.segment_ticks} * run.count;
    EXPECT_EQ(run_ticks, shaped.reference->last_tick()) << "the runs cover the shaped program";
    for (std::size_t a = 0; a < 3; ++a) {
      const ShapedAxisFit& fit = fits[a];
      const std::optional<Shaper> shaper = specs[a] ? std::optional<Shaper>(MakeShaper(*specs[a])) : std::nullopt;
      uint64_t tick = 0;
      PositionQ32_32 at = fit.start;
      ASSERT_EQ(fit.knots.size(), fit.segments.size());
      for (std::size_t i = 0; i < fit.segments.size(); ++i) {
        const AxisCubic& segment = fit.segments[i];
        ASSERT_EQ(segment.start_position().raw(), at.raw()) << "segments chain exactly";
        ASSERT_EQ(segment.ticks(), fits[0].segments[i].ticks()) << "every axis on the same segment boundaries";
        for (uint32_t k = 1; k <= segment.ticks(); ++k) {
          const double t = static_cast<double>(tick + k);
          double expected = 0;
          if (shaper) {
            for (std::size_t i = 0; i < shaper->amplitudes.size(); ++i) {
              expected += shaper->amplitudes[i] * ProgramPositionAt(program, t - shaper->times_s[i] * program.tick_hz)[a];
            }
            expected /= shaper->AmplitudeSum();
          } else {
            expected = ProgramPositionAt(program, t)[a];
          }
          ASSERT_LE(std::fabs(segment.SetpointAt(k).value() - expected * program.counts_per_unit[a]), bound + 1e-3)
              << ShaperTypeName(type) << " axis " << a << " tick " << tick + k;
        }
        tick += segment.ticks();
        at = segment.end_position();
      }
      EXPECT_EQ(tick, shaped.reference->last_tick());
      EXPECT_EQ(fit.segments.back().SetpointAt(fit.segments.back().ticks()).value(), 0) << "back at the start";
      EXPECT_LE(fit.max_deviation_counts, bound);
      // Not one segment per tick: the fit uses the segments' length where the motion allows.
      EXPECT_LT(fit.segments.size() * 8, tick) << ShaperTypeName(type) << " axis " << a;
    }
    // Deterministic: the same knots bit for bit.
    const std::vector<ShapedAxisFit> again = FitShapedReference(*shaped.reference, program.counts_per_unit, bound).axes;
    for (std::size_t a = 0; a < 3; ++a) {
      ASSERT_EQ(again[a].knots.size(), fits[a].knots.size());
      for (std::size_t i = 0; i < fits[a].knots.size(); ++i) {
        EXPECT_EQ(again[a].knots[i].position.raw(), fits[a].knots[i].position.raw());
        EXPECT_EQ(again[a].knots[i].velocity.raw(), fits[a].knots[i].velocity.raw());
      }
    }
  }
  EXPECT_THROW(FitShapedReference(*ShapeProgram(program, {std::nullopt, std::nullopt, std::nullopt}).reference,
                                  {100, 100}, 0.75), std::invalid_argument);
}

// The peak |y - x_end| of a load on a spring (base excitation, y'' = w^2 (x - y) + 2 zeta w
// (x' - y')) over the half second after `settled_tick`, integrated by RK4 at 10 kHz.
double ResidualSwing(const ShapedReference& reference, double freq_hz, double zeta, double settled_tick) {
  const double w = 2 * kPi * freq_hz, hz = reference.timeline().tick_hz(), dt = 1e-4;
  const double end_tick = settled_tick + 0.5 * hz;
  auto accel = [&](double tick, double y, double v) {
    const MotionState x = reference.AtTick(tick);
    return w * w * (x.position[0] - y) + 2 * zeta * w * (x.velocity[0] - v);
  };
  double y = reference.AtTick(0).position[0], v = 0, worst = 0;
  const double x_end = reference.AtTick(end_tick).position[0];
  for (double t = 0; t * hz < end_tick; t += dt) {
    const double tk = t * hz, half = 0.5 * dt * hz;
    const double a1 = accel(tk, y, v);
    const double a2 = accel(tk + half, y + 0.5 * dt * v, v + 0.5 * dt * a1);
    const double a3 = accel(tk + half, y + 0.5 * dt * (v + 0.5 * dt * a1), v + 0.5 * dt * a2);
    const double a4 = accel(tk + 2 * half, y + dt * (v + 0.5 * dt * a2), v + dt * a3);
    y += dt * (v + dt * (a1 + a2 + a3) / 6);
    v += dt * (a1 + 2 * a2 + 2 * a3 + a4) / 6;
    if (tk >= settled_tick) worst = std::max(worst, std::fabs(y - x_end));
  }
  return worst;
}

// The point of it all, integrated independently of the residual formula: a 20 Hz, zeta 0.05
// load rings after an unshaped trapezoid; ZV tuned to it leaves almost nothing, EI stays
// within 10 % of the unshaped ringing with the resonance 20 % off its design frequency.
TEST(ShapedReference, CancelsTheRingingOfALoadOnASpring) {
  const Program program = PlanScenario(ParseScenario(R"({"tick_hz": 1000,
    "axes": [{"name": "slide", "unit": "mm", "counts_per_unit": 80}],
    "moves": [{"path": {"type": "polyline", "points": [[0], [100]]},
               "profile": {"type": "trapezoid", "v_max": 400, "a_max": 8000}, "dwell_s": 0.4}]})", "spring.json"));
  const double settled = static_cast<double>(program.moves[0].ticks) + 60;  // past every T_n below
  auto swing = [&](std::optional<ShaperSpec> spec, double resonance_hz) {
    const ShapedProgram shaped = ShapeProgram(program, {spec});
    return ResidualSwing(*shaped.reference, resonance_hz, 0.05, settled);
  };
  const double unshaped = swing(std::nullopt, 20);
  ASSERT_GT(unshaped, 0.05);  // mm, 4 counts: the move does excite the mode
  EXPECT_LT(swing(ShaperSpec{ShaperType::kZv, 20, 0.05}, 20), 0.01 * unshaped);
  for (const double resonance : {16.0, 20.0, 24.0}) {
    const double plain = swing(std::nullopt, resonance);
    ASSERT_GT(plain, 0.02) << resonance << " Hz";
    EXPECT_LT(swing(ShaperSpec{ShaperType::kEi, 20, 0.05}, resonance), 0.1 * plain) << resonance << " Hz";
  }
}

TEST(ProgramTimeline, RefusesMovesThatDoNotFollowOneAnother) {
  const Program program = PlanScenario(ParseScenario(kCurvedScenario, "curved.json"));
  const ReferenceMove* first = program.moves[0].reference.get();
  EXPECT_THROW(ProgramTimeline(1000, 3, {}), std::invalid_argument);
  EXPECT_THROW(ProgramTimeline(1000, 3, {{first, 0, 10, 0}, {first, 11, 10, 0}}), std::invalid_argument);
  EXPECT_THROW(ProgramTimeline(1000, 3, {{first, 0, 0, 0}}), std::invalid_argument);
  EXPECT_NO_THROW(ProgramTimeline(1000, 3, {{first, 0, 10, 2}, {first, 12, 10, 0}}));
}

std::string ErrorOf(const std::string& axis_shaper, const std::string& move_tail = "") {
  const std::string text = R"({"tick_hz": 1000, "axes": [{"name": "x", "counts_per_unit": 10, "shaper": )" + axis_shaper +
                           R"(}], "moves": [{"path": {"type": "polyline", "points": [[0], [10]]},
                           "profile": {"type": "constant", "duration_s": 1})" + move_tail + "}]}";
  try {
    ParseScenario(text, "s.json");
  } catch (const InputError& error) {
    return error.pointer() + ": " + error.message();
  }
  return "";
}

TEST(ShaperScenario, BadShapersNameTheirPointer) {
  EXPECT_EQ(ErrorOf(R"({"type": "zvv", "freq_hz": 20})").rfind("/axes/0/shaper/type: unknown shaper type \"zvv\"", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"type": "zv", "freq_hz": 0})"), "/axes/0/shaper/freq_hz: must be greater than 0");
  EXPECT_EQ(ErrorOf(R"({"type": "zv", "freq_hz": 20, "damping_ratio": 1})").rfind("/axes/0/shaper/damping_ratio: ", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"type": "zv", "freq_hz": 20, "damping_ratio": -0.1})").rfind("/axes/0/shaper/damping_ratio: ", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"type": "zv", "freq_hz": 1e-6})").rfind("/axes/0/shaper/freq_hz: the shaper would last", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"type": "zv", "freq_hz": 20, "q": 1})").rfind("/axes/0/shaper", 0), 0u);
  // ZV at 10 Hz, zeta 0.1, settles 0.05025 s after the move: a 0.05 s pulse needs 0.10025 s of dwell.
  EXPECT_EQ(ErrorOf(R"({"type": "zv", "freq_hz": 10})", R"(, "dwell_s": 0.1, "trigger_pulse_s": 0.05)").rfind(
                "/moves/0/dwell_s: move 0's dwell of 0.1 s cannot hold its trigger pulse at rest", 0),
            0u);
  EXPECT_EQ(ErrorOf(R"({"type": "zv", "freq_hz": 10})", R"(, "dwell_s": 0.11, "trigger_pulse_s": 0.05)"), "");
}

TEST(ShaperScenario, DefaultsAreFilledInAndShapedScenariosPlan) {
  const std::string text = R"({"tick_hz": 1000, "axes": [{"name": "x", "counts_per_unit": 10},
    {"name": "y", "counts_per_unit": 10, "shaper": {"type": "3hump_ei", "freq_hz": 12.5}}],
    "moves": [{"path": {"type": "polyline", "points": [[0, 0], [10, 5]]}, "profile": {"type": "constant", "duration_s": 1}}]})";
  const Scenario scenario = ParseScenario(text, "s.json");
  EXPECT_FALSE(scenario.axes[0].shaper);
  ASSERT_TRUE(scenario.axes[1].shaper);
  EXPECT_EQ(scenario.axes[1].shaper->type, ShaperType::kThreeHumpEi);
  EXPECT_EQ(scenario.axes[1].shaper->freq_hz, 12.5);
  EXPECT_EQ(scenario.axes[1].shaper->damping_ratio, 0.1);
  const Program shaped = PlanScenario(scenario);
  const Program program = PlanScenario(WithoutShapers(scenario));
  EXPECT_DOUBLE_EQ(shaped.shaping.at(1).added_duration_s, MakeShaper(*scenario.axes[1].shaper).duration_s());
  EXPECT_GT(shaped.last_tick, program.last_tick);
  EXPECT_NE(shaped.blob, program.blob);
}

}  // namespace
}  // namespace glidepath::host
