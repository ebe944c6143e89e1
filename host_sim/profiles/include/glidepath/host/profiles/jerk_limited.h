// PlanJerkLimited: a jerk-limited motion along a curved path under per-axis velocity,
// acceleration and jerk limits, as the cubic profile pieces the core runs.
#pragma once

#include "glidepath/host/arclength/arc_length_table.h"
#include "glidepath/host/geometry/path.h"
#include "glidepath/host/profiles/time_optimal.h"

namespace glidepath::host {

// The jerk-limited rest-to-rest motion along a path that is not one straight line (a straight
// line is the scurve in closed form: PlanTimeOptimal). The method, after Biagiotti & Melchiorri's
// FIR-filter trajectories, in three steps:
// 1. The velocity/acceleration-optimal profile (PlanTimeOptimal without j_max), its path speed
//    also capped where the jerk of the geometry itself would bind: |q'''_i| v^3 within 0.9 of
//    j_max_i, and around every join where the curvature steps (a G1 join: the axis acceleration
//    steps by dq''_i v^2 within one tick, so v^2 <= j_max_i tick_s / (2 |dq''_i|) there, over a
//    stretch one filter window long on either side). Optionally (each window is tried with and
//    without) also by the window's cap: a sharp dip of those caps or of the maximum-velocity
//    curve held flat for W at its speed (so the base brakes and speeds up a window apart), and
//    toward every low speed a ramp no steeper than 0.97 of the path's braking, easing off toward
//    the top speed (so the base rides it rather than braking into a wall).
// 2. Each stretch between stops of that profile (its ends, every corner) averaged over a sliding
//    window of W seconds: s_W(t) = (1/W) int_{t-W}^t s. Its path velocity and acceleration are
//    averages of the originals' and its path jerk is (s''(t) - s''(t - W)) / W: piecewise cubic
//    in t, constant jerk per piece, at rest at every stop; W later per stretch.
// 3. The whole stretched in time by the least factor r >= 1 that brings every axis within its
//    limits (v scales by 1/r, a by 1/r^2, jerk by 1/r^3, a curvature step over a tick by 1/r^2),
//    checked on a dense sample of the profile and at every G1 join, with a 0.2 % margin.
// W is tried at a few multiples of max_i a_max_i / j_max_i, with and without the window's cap;
// the fastest result is kept.
// Needs limits.tick_s > 0 (where a curvature step is taken). Throws std::invalid_argument as
// PlanTimeOptimal does, and when tick_s is not > 0.
TimeOptimalPlan PlanJerkLimited(const Path& path, const ArcLengthTable& table, const PathLimits& limits,
                                const TimeOptimalOptions& options = {});

// q' = dq/ds, q'' and q''' of the path at arc length s (in `piece` at parameter u): what axis
// velocity, acceleration and jerk follow from s(t) by (v, a, j)_i = q'_i s', q''_i s'^2 + q'_i s'',
// q'''_i s'^3 + 3 q''_i s' s'' + q'_i s'''.
struct ArcDerivatives {
  Point d1{}, d2{}, d3{};
};
ArcDerivatives ArcDerivativesAt(const CubicPiece& piece, int axes, double u);

}  // namespace glidepath::host
