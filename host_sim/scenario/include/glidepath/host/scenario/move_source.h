// MoveSource: a program's moves, pulled one at a time (by the planner: PlanMoves), so that a long
// program need never be held whole.
#pragma once

#include <cstddef>
#include <optional>

#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host {

// Where a program's moves come from, in order: a scenario in memory, a generator, a reader that
// parses them as they are asked for.
class MoveSource {
 public:
  virtual ~MoveSource() = default;
  // The next move, checked as ParseScenario checks a scenario's moves (its pointer set), or
  // nothing after the last. May throw InputError for a bad move.
  virtual std::optional<MoveSpec> Next() = 0;
};

// A scenario's own moves.
class ScenarioMoves final : public MoveSource {
 public:
  explicit ScenarioMoves(const Scenario& scenario) : scenario_(scenario) {}
  std::optional<MoveSpec> Next() override {
    if (next_ == scenario_.moves.size()) return std::nullopt;
    return scenario_.moves[next_++];
  }

 private:
  const Scenario& scenario_;
  std::size_t next_ = 0;
};

}  // namespace glidepath::host
