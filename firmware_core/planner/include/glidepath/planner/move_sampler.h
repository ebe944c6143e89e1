// MoveSampler: one tick of a decoded move, tau = j/K -> profile -> s -> table -> u -> curve.
#pragma once

#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/base/status.h"
#include "glidepath/plan/move_storage.h"
#include "glidepath/plan/plan_format.h"

namespace glidepath {

// The exact position and the velocity of every axis at one tick of a move.
struct MovePoint {
  PositionQ32_32 position[kMaxPlanAxes];
  VelocityQ32_32 velocity[kMaxPlanAxes];  // counts per tick
};

// Evaluates a move at integer ticks j in [0, K]: tau = j / K rounded to UnitQ2_30; s and ds/dtau
// from the profile; piece, u and du/ds from the arc-length table; C(u) and dC/du from the curve.
// The velocity per tick is dC/du * du/ds * ds/dtau / K, formed as du/dtau / K in Q.64 (one long
// division) and then scaled by dC/du, so that it keeps about 60 significant bits whatever K is:
// du per tick is Q62 while below 2, and gives up fraction bits only where a tiny piece is crossed
// in less than half a tick (so every move that sampled before samples bit for bit the same).
// At j = 0 and j = K the position is exactly the move's start and end. Constant time per call
// (the table's span hint makes the lookup O(1) while j grows).
class MoveSampler {
 public:
  // Starts on a move decoded by PlanReader (it must outlive the sampler's use of it).
  void Start(const MoveStorage& move, uint32_t axis_count);

  // Returns:
  //   kOk
  //   kInvalidArgument  j > K, or Start() was not called
  //   kOverflow         a velocity does not fit VelocityQ32_32 (or the curve moves 2^55 units
  //                     of u or more per tick); the host's certifier never lets that through
  [[nodiscard]] Status Sample(uint32_t j, MovePoint* out);

 private:
  const MoveStorage* move_ = nullptr;
  uint32_t axis_count_ = 0;
  uint32_t span_hint_ = 0;
};

}  // namespace glidepath
