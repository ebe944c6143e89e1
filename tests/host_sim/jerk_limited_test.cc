// profiles/ jerk_limited: "optimal" moves on curved paths with j_max on the axes keep every axis's
// velocity, acceleration and jerk within its limits at every tick, against the jerk-free optimum
// of an independent fine grid (a lower bound); straight lines stay the closed-form scurve.
#include "glidepath/host/profiles/jerk_limited.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "glidepath/host/arclength/arc_length_table.h"
#include "glidepath/host/geometry/builders.h"
#include "glidepath/host/planner/blend.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/profiles/time_optimal.h"
#include "glidepath/host/reference/reference_move.h"
#include "glidepath/host/scenario/scenario.h"
#include "phase_plane_reference.h"

namespace glidepath::host {
namespace {

using nlohmann::json;
using phase_plane_reference::ReferenceDuration;

struct JerkCase {
  const char* name;
  Path path;
  std::vector<double> v, a, j;
  double bound = 0;  // the largest duration / lower bound the test accepts (measured, plus room)
};

std::vector<JerkCase> Cases() {
  std::vector<JerkCase> cases;
  cases.push_back({"quarter arc",
                   MakeBezierPath(2, {{0, 0}, {27.614, 0}, {50, 22.386}, {50, 50}}),
                   {300, 200},
                   {3000, 2000},
                   {1e5, 5e4},
                   1.17});
  cases.push_back({"hairpin",
                   MakeCatmullRomPath(2, {{0, 0}, {100, 0}, {103, 3}, {100, 6}, {0, 6}}),
                   {300, 300},
                   {3000, 3000},
                   {1e5, 1e5},
                   1.30});
  std::vector<Point> spiral;
  for (int k = 0; k <= 24; ++k) {
    const double angle = 0.5 * k, r = 5 + 2.0 * k;
    spiral.push_back({r * std::cos(angle), r * std::sin(angle), 1.5 * k});
  }
  cases.push_back({"spiral",
                   MakeCatmullRomPath(3, spiral),
                   {250, 250, 50},
                   {2500, 2500, 500},
                   {5e4, 5e4, 1e4},
                   2.12});
  cases.push_back({"square, corners stop",
                   MakePolylinePath(2, {{0, 0}, {100, 0}, {100, 100}, {0, 100}, {0, 0}}),
                   {300, 300},
                   {3000, 3000},
                   {5e4, 5e4},
                   1.16});
  return cases;
}

json CubicPath(const Path& path) {
  json pieces = json::array();
  for (const CubicPiece& p : path.pieces()) {
    json piece = {{"a", json::array()}, {"b", json::array()}, {"c", json::array()}, {"d", json::array()}};
    for (int i = 0; i < path.axis_count(); ++i) {
      piece["a"].push_back(p.a[i]);
      piece["b"].push_back(p.b[i]);
      piece["c"].push_back(p.c[i]);
      piece["d"].push_back(p.d[i]);
    }
    pieces.push_back(piece);
  }
  return {{"type", "cubic"}, {"pieces", pieces}};
}

json Scenario(const JerkCase& c, const json& path, bool jerk) {
  json axes = json::array();
  const char* names[] = {"x", "y", "z"};
  for (int i = 0; i < c.path.axis_count(); ++i) {
    json axis = {{"name", names[i]}, {"unit", "mm"}, {"counts_per_unit", 100}, {"v_max", c.v[i]}, {"a_max", c.a[i]}};
    if (jerk) axis["j_max"] = c.j[i];
    axes.push_back(axis);
  }
  return {{"tick_hz", 1000}, {"axes", axes}, {"moves", {{{"path", path}, {"profile", {{"type", "optimal"}}}}}}};
}

Program Plan(const json& scenario) { return PlanScenario(ParseScenario(scenario.dump(), "jerk.json")); }

PathLimits Limits(const JerkCase& c) {
  PathLimits l;
  for (std::size_t i = 0; i < c.v.size(); ++i) {
    l.v_max[i] = c.v[i];
    l.a_max[i] = c.a[i];
  }
  return l;
}

// The speeds no motion within the jerk limits can pass a G1 join faster than, measured tick to
// tick: there the acceleration steps by dq''_i v^2 within one tick, so v^2 <= j_max_i tick / |dq''_i|.
std::vector<std::pair<double, double>> CurvatureStepCaps(const JerkCase& c, double tick_s) {
  const ArcLengthTable table(c.path);
  std::vector<std::pair<double, double>> caps;
  for (std::size_t p = 0; p + 1 < c.path.piece_count(); ++p) {
    const ArcDerivatives left = ArcDerivativesAt(c.path.piece(p), c.path.axis_count(), 1.0);
    const ArcDerivatives right = ArcDerivativesAt(c.path.piece(p + 1), c.path.axis_count(), 0.0);
    double x = INFINITY;
    for (int i = 0; i < c.path.axis_count(); ++i) {
      const double step = std::fabs(right.d2[i] - left.d2[i]);
      if (step > 0 && std::isfinite(step)) x = std::min(x, c.j[i] * tick_s / step);
    }
    if (x < INFINITY) caps.push_back({table.PieceStart(p + 1), std::sqrt(x)});
  }
  return caps;
}

// Every tick of the certified reference within every limit (x1.001); never faster than an
// independent fine-grid phase-plane optimum without jerk limits but with the speed caps every
// jerk-limited motion obeys at the curvature steps (a lower bound), and the gap stated.
TEST(JerkLimited, CurvedPathsKeepEveryAxisWithinVelocityAccelerationAndJerkAtEveryTick) {
  for (const JerkCase& c : Cases()) {
    const Program program = Plan(Scenario(c, CubicPath(c.path), true));
    ASSERT_EQ(program.moves.size(), 1u) << c.name;
    const PlannedMove& move = program.moves[0];
    ASSERT_TRUE(move.optimal) << c.name;
    EXPECT_FALSE(move.optimal->closed_form) << c.name;
    for (int i = 0; i < c.path.axis_count(); ++i) {
      EXPECT_LE(move.max_velocity[i], c.v[i] * 1.001) << c.name << " axis " << i;
      EXPECT_LE(move.max_acceleration[i], c.a[i] * 1.001) << c.name << " axis " << i;
      EXPECT_LE(move.max_jerk[i], c.j[i] * 1.001) << c.name << " axis " << i;
    }
    EXPECT_LE(program.certification.max_deviation_counts, program.certification.bound_counts) << c.name;
    const double jerk_free = ReferenceDuration(c.path, Limits(c), 400.0);
    const double lower_bound = ReferenceDuration(c.path, Limits(c), 400.0, CurvatureStepCaps(c, 1e-3));
    const double duration = move.ticks / 1000.0;
    std::printf("%-22s jerk-limited %.4f s; fine grid: jerk-free %.4f s, with the curvature-step caps %.4f s: gap %+.2f %%\n",
                c.name, duration, jerk_free, lower_bound, 100 * (duration / lower_bound - 1));
    EXPECT_GE(duration, lower_bound * (1 - 1e-3)) << c.name;
    // Measured (the figures printed above, in host_sim/README.md): arc +15.1 %, hairpin +27.1 %,
    // spiral +108.6 % (its 23 curvature steps), square +14.1 %; each case's bound is that plus
    // about 2 points.
    EXPECT_LT(duration, c.bound * lower_bound) << c.name;
  }
}

// Jerk-free, the same path runs faster than jerk-limited, and its jerk goes past j_max: the test
// above can fail.
TEST(JerkLimited, TheJerkLimitBindsOnTheseCases) {
  const JerkCase c = Cases()[0];
  const Program free = Plan(Scenario(c, CubicPath(c.path), false));
  const Program limited = Plan(Scenario(c, CubicPath(c.path), true));
  EXPECT_GT(free.moves[0].max_jerk[0], 2 * c.j[0]);
  EXPECT_GT(limited.duration_s(), free.duration_s());
}

// The blend of a corner between straight pieces is curvature-continuous (its inner control
// points both on the corner: zero curvature at its ends, as on the lines), so the axis
// acceleration never steps where a blend starts or ends.
TEST(JerkLimited, BlendsBetweenStraightPiecesAreCurvatureContinuous) {
  const Path blended =
      BlendCorners(MakePolylinePath(2, {{0, 0}, {100, 0}, {100, 100}, {0, 100}, {0, 0}}), 0.5);
  ASSERT_EQ(blended.piece_count(), 7u);
  for (std::size_t p = 0; p + 1 < blended.piece_count(); ++p) {
    const ArcDerivatives left = ArcDerivativesAt(blended.piece(p), 2, 1.0);
    const ArcDerivatives right = ArcDerivativesAt(blended.piece(p + 1), 2, 0.0);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(left.d2[i], 0, 1e-9) << "join " << p;
      EXPECT_NEAR(right.d2[i], 0, 1e-9) << "join " << p;
    }
  }
  // Inside, the blend does bend (the test above is not vacuous).
  const ArcDerivatives middle = ArcDerivativesAt(blended.piece(1), 2, 0.5);
  EXPECT_GT(std::hypot(middle.d2[0], middle.d2[1]), 0.5);
}

// Blended polylines with j_max flow through their corners within every limit at every tick, and
// take less time than stopping at each corner (the square: 1.959 s against 1.977 s; the zigzag:
// 2.193 s against 2.213 s).
TEST(JerkLimited, BlendedCornersFlowWithinTheJerkLimitFasterThanStopping) {
  const JerkCase c = Cases()[3];
  std::vector<std::vector<double>> zigzag;
  for (int k = 0; k <= 10; ++k) zigzag.push_back({10.0 * k, 10.0 * (k % 2)});
  const std::vector<std::vector<std::vector<double>>> polylines = {
      {{0, 0}, {100, 0}, {100, 100}, {0, 100}, {0, 0}}, zigzag};
  for (const auto& points : polylines) {
    json scenario = Scenario(c, {{"type", "polyline"}, {"points", points}}, true);
    scenario["moves"][0]["blend"] = 0.5;
    const Program program = Plan(scenario);
    const PlannedMove& move = program.moves[0];
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(move.max_velocity[i], c.v[i] * 1.001) << i;
      EXPECT_LE(move.max_acceleration[i], c.a[i] * 1.001) << i;
      EXPECT_LE(move.max_jerk[i], c.j[i] * 1.001) << i;
    }
    EXPECT_LE(program.certification.max_deviation_counts, program.certification.bound_counts);
    double slowest = INFINITY;
    ReferenceCursor cursor(*move.reference);
    for (uint32_t j = move.ticks / 20; j < move.ticks - move.ticks / 20; ++j) {
      const ReferenceState state = cursor.Advance(static_cast<double>(j) / move.ticks);
      slowest = std::min(slowest, std::hypot(state.velocity[0], state.velocity[1]));
    }
    EXPECT_GT(slowest, 0.5);
    json stopping = scenario;
    stopping["moves"][0].erase("blend");
    const double stop_s = Plan(stopping).duration_s();
    std::printf(
        "%zu corners with j_max: blended 0.5 mm %.3f s (slowest %.2f mm/s), stopping at the "
        "corners %.3f s\n",
        points.size() - 2, program.duration_s(), slowest, stop_s);
    EXPECT_LT(program.duration_s(), stop_s);
  }
}

// Multi-axis straight lines stay the closed form (the scurve of the binding limits).
TEST(JerkLimited, StraightLinesStayTheClosedFormScurve) {
  JerkCase c = Cases()[0];
  const Program program = Plan(Scenario(c, {{"type", "polyline"}, {"points", {{0, 0}, {30, 40}}}}, true));
  ASSERT_TRUE(program.moves[0].optimal);
  EXPECT_TRUE(program.moves[0].optimal->closed_form);
  EXPECT_EQ(program.moves[0].profile->type(), ProfileType::kScurve);
}

TEST(JerkLimited, NeedsTheTickPeriod) {
  const JerkCase c = Cases()[0];
  const ArcLengthTable table(c.path);
  PathLimits limits = Limits(c);
  limits.j_max[0] = limits.j_max[1] = 1e5;
  EXPECT_THROW(PlanJerkLimited(c.path, table, limits), std::invalid_argument);
  limits.tick_s = 1e-3;
  EXPECT_GT(PlanJerkLimited(c.path, table, limits).duration_s, 0);
}

}  // namespace
}  // namespace glidepath::host
