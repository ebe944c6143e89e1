// MoveSource and MoveFeed: a program's moves pulled by the planner one at a time, so that a long
// program is never held whole: only the few moves its look-ahead window reaches.
#pragma once

#include <cstddef>
#include <deque>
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

// The moves the planner holds, by their index in the program: pulled from the source as far as
// it looks ahead, dropped once it will not look back at them.
class MoveFeed {
 public:
  explicit MoveFeed(MoveSource& source) : source_(source) {}

  // Whether the program has a move k (pulling up to it).
  bool Has(std::size_t k) {
    while (!ended_ && first_ + moves_.size() <= k) {
      std::optional<MoveSpec> move = source_.Next();
      if (!move) {
        ended_ = true;
        break;
      }
      moves_.push_back(std::move(*move));
    }
    return k >= first_ && k < first_ + moves_.size();
  }
  // Move k, which must exist and not have been dropped; the reference stays valid until
  // ForgetBefore drops it.
  const MoveSpec& At(std::size_t k) {
    if (k < first_ || !Has(k)) throw std::logic_error("MoveFeed: move " + std::to_string(k) + " is not held");
    return moves_[k - first_];
  }
  // Drops the moves before k.
  void ForgetBefore(std::size_t k) {
    while (first_ < k && !moves_.empty()) {
      moves_.pop_front();
      ++first_;
    }
  }
  std::size_t held() const { return moves_.size(); }

 private:
  MoveSource& source_;
  std::deque<MoveSpec> moves_;  // moves first_ .. first_ + size - 1
  std::size_t first_ = 0;
  bool ended_ = false;
};

}  // namespace glidepath::host
