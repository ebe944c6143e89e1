// FakeStepper: step and direction edges to a position, with per-tick rate and timing checks.
#include "glidepath/host/fakes/fake_stepper.h"

#include <cstdio>
#include <utility>

namespace glidepath::host {

FakeStepper::FakeStepper(std::string axis_name, FakeOutputLine& step, FakeOutputLine& dir,
                         const StepperSettings& settings, uint32_t tick_hz)
    : axis_name_(std::move(axis_name)), step_(step), dir_(dir), settings_(settings),
      tick_hz_(tick_hz) {
  step_.set_record_edges(false);
  step_.set_listener([this](bool active) { OnStep(active); });
  dir_.set_listener([this](bool) { OnDirection(); });
}

void FakeStepper::OnStep(bool active) {
  if (!active) return;
  ++tick_pulses_;
  if (dir_.active()) {
    ++position_;
    ++forward_steps_;
    ++tick_steps_;
  } else {
    --position_;
    ++backward_steps_;
    --tick_steps_;
  }
}

void FakeStepper::OnDirection() {
  if (step_.active()) Violate("direction changed while the step line was active");
}

void FakeStepper::EndTick(uint64_t tick) {
  const double rate = static_cast<double>(tick_pulses_) * tick_hz_;
  if (rate > peak_step_hz_) peak_step_hz_ = rate;
  if (rate > settings_.max_step_hz) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "%llu steps in tick %llu is %.0f steps/s, above the stepper's %.0f steps/s",
                  static_cast<unsigned long long>(tick_pulses_),
                  static_cast<unsigned long long>(tick), rate, settings_.max_step_hz);
    Violate(what);
  }
  last_tick_steps_ = tick_steps_;
  tick_steps_ = 0;
  tick_pulses_ = 0;
}

void FakeStepper::Violate(const std::string& what) {
  ++violations_;
  if (violation_.empty()) violation_ = what;
}

}  // namespace glidepath::host
