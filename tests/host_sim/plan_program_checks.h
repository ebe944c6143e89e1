// Test helper: a TickObserver that checks every tick of a certification run against issue 6's
// promises (within the bound, exact ends, never backwards along the path).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "glidepath/host/certifier/certifier.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host::testing {

class ProgramChecker : public TickObserver {
 public:
  explicit ProgramChecker(const Scenario& scenario) : scenario_(scenario) {}

  void OnTick(const TickView& t) override {
    const std::size_t axes = t.setpoints->size();
    if (t.tick == 0) {
      first_.assign(axes, 0);
      for (std::size_t a = 0; a < axes; ++a) first_[a] = (*t.setpoints)[a].position;
    }
    last_.assign(axes, 0);
    for (std::size_t a = 0; a < axes; ++a) {
      last_[a] = (*t.setpoints)[a].position;
      worst_ = std::max(worst_, std::fabs(last_[a] - t.reference_counts[a]));
    }
    if (!previous_setpoint_.empty()) {
      // Along the path: the setpoints' step projected on the reference's step never goes back.
      double along = 0;
      for (std::size_t a = 0; a < axes; ++a) {
        along += (last_[a] - previous_setpoint_[a]) * (t.reference_counts[a] - previous_reference_[a]);
      }
      if (along < 0) ++backwards_;
    }
    previous_setpoint_ = last_;
    previous_reference_.assign(t.reference_counts, t.reference_counts + axes);
    ++ticks_;
  }

  // The checks after the run.
  void Verify(const Program& program, const std::string& what) const {
    const double bound = 0.5 + scenario_.tolerance_counts;
    EXPECT_LE(worst_, bound) << what;
    EXPECT_LE(program.certification.max_deviation_counts, bound) << what;
    EXPECT_EQ(ticks_, program.last_tick + 1) << what;
    EXPECT_EQ(backwards_, 0u) << what;
    const Point start = scenario_.moves.front().path->Start();
    const Point end = scenario_.moves.back().path->End();
    for (std::size_t a = 0; a < first_.size(); ++a) {
      const double k = scenario_.axes[a].counts_per_unit;
      EXPECT_EQ(first_[a], std::llround(start[a] * k)) << what << " axis " << a;
      EXPECT_EQ(last_[a], std::llround(end[a] * k)) << what << " axis " << a;
    }
  }

 private:
  const Scenario& scenario_;
  std::vector<int32_t> first_, last_, previous_setpoint_;
  std::vector<double> previous_reference_;
  double worst_ = 0;
  uint64_t backwards_ = 0;
  uint64_t ticks_ = 0;
};

}  // namespace glidepath::host::testing
