// ProfileSpec: a move's profile as the scenario states it, before the move's length is known.
#pragma once

#include <limits>
#include <vector>

#include "glidepath/profile/profile_desc.h"

namespace glidepath::host {

// One user point of a table profile: normalized time tau and normalized distance s.
struct TablePoint {
  double tau = 0;
  double s = 0;
};

// The parameters of one profile; only those of `type` are meaningful, the others stay zero.
// ParseProfile guarantees the ranges noted here.
struct ProfileSpec {
  ProfileType type = ProfileType::kConstant;
  double duration_s = 0;           // constant, ease, accel, table: > 0; trapezoid, scurve: 0
  double k1 = 0, k2 = 0;           // ease: 0 <= k1 <= k2 <= 1
  double t1 = 0, t2 = 0;           // accel: 0 <= t1 <= t2 <= 1
  std::vector<TablePoint> points;  // table: 2..kMaxProfilePieces+1 points, (0,0) .. (1,1)
  std::vector<size_t> rest_points;  // table: indices of points where ds/dtau = 0 (keyframes)
  double v_max = 0;                // trapezoid, scurve: > 0, path units/s
  double a_max = 0;                // trapezoid, scurve: > 0, path units/s^2
  double j_max = 0;                // scurve: > 0, path units/s^3
  bool fit = false;                // stretch the duration until the axis limits hold
  // "optimal": the time-optimal motion under the axes' own limits (PlanTimeOptimal), run by the
  // core as a table (type is kTable); v_path caps the path speed (> 0; infinity when absent).
  bool optimal = false;
  double v_path = std::numeric_limits<double>::infinity();
};

// Table points: at most one per piece the core can hold, plus one.
inline constexpr size_t kMaxTablePoints = kMaxProfilePieces + 1;
// The smallest step in tau between table points (2^-24): keeps ds/dtau within the core's formats.
inline constexpr double kMinTableStep = 1.0 / (1 << 24);

}  // namespace glidepath::host
