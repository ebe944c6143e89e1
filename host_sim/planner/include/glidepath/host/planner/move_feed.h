// MoveFeed: the moves the planner holds of a program it pulls from a MoveSource: only the few
// its look-ahead window reaches.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>

#include "glidepath/host/scenario/move_source.h"

namespace glidepath::host {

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
