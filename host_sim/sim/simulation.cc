// Simulation: the tick loop, fault injection, the stop and the run's report.
#include "glidepath/host/sim/simulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "glidepath/base/assert.h"
#include "glidepath/host/fakes/tick_time.h"

namespace glidepath::host {

const char* SimOutcomeName(SimOutcome outcome) {
  switch (outcome) {
    case SimOutcome::kCompleted: return "completed";
    case SimOutcome::kStopped: return "stopped";
    case SimOutcome::kDriveFailed: return "drive_failed";
    case SimOutcome::kError: return "error";
  }
  return "unknown";
}

namespace {

std::string Quoted(const std::string& name) { return "\"" + name + "\""; }

std::string Seconds(uint64_t tick, uint32_t tick_hz) {
  char text[48];
  std::snprintf(text, sizeof text, "%.3f s", static_cast<double>(tick) / tick_hz);
  return text;
}

double FeedForwardCountsPerTick(const AxisSetpoint& setpoint) {
  return static_cast<double>(setpoint.velocity.raw()) / 65536.0;
}

// The longest a run may take: the program, every starve, the longest stop twice over, 1 s.
uint64_t TickBound(const SimProgram& program, const std::vector<Fault>& faults, uint64_t program_ticks) {
  uint64_t starve = 0;
  for (const Fault& f : faults) starve += f.duration_ticks;
  double longest_stop_s = 0.0;
  for (const SimAxis& axis : program.axes) {
    const double stop_s = axis.v_max && axis.a_max ? *axis.v_max / *axis.a_max : 60.0;
    longest_stop_s = std::max(longest_stop_s, stop_s);
  }
  return program_ticks + starve +
         static_cast<uint64_t>(std::ceil(2.0 * longest_stop_s * program.tick_hz)) + program.tick_hz;
}

// The loop's state between ticks.
class Runner {
 public:
  Runner(const SimProgram& program, const std::vector<Fault>& faults, TickSource& source,
         TickClock& clock, SimRig& rig, const SimRunOptions& options)
      : program_(program), faults_(faults), source_(source), clock_(clock), rig_(rig),
        options_(options), n_(program.axes.size()), dead_(n_, false) {
    GLIDEPATH_ASSERT(n_ > 0 && n_ <= static_cast<size_t>(kDefaultMaxAxes));
    GLIDEPATH_ASSERT(source.axis_count() == n_ && rig.axis_count() == n_);
    report_.axes.resize(n_);
  }

  SimReport Run();

 private:
  bool Tick(uint64_t tick);  // false: the run ends
  void ApplyFault(const Fault& fault, uint64_t tick);
  void CheckStopInputs(uint64_t tick);
  void RequestStop(const std::string& cause, uint64_t tick);
  void AxisFailed(size_t axis, uint64_t tick);
  void Trigger(uint64_t tick, bool on);
  void TrackDwell(uint64_t tick, bool dwelling);
  void Fail(const std::string& message) {
    report_.outcome = SimOutcome::kError;
    report_.message = message;
  }
  void Event(SimEvent::Kind kind, uint64_t tick, std::string label) {
    report_.events.push_back(SimEvent{kind, tick, std::move(label)});
  }
  void Finish(uint64_t ticks);

  const SimProgram& program_;
  const std::vector<Fault>& faults_;
  TickSource& source_;
  TickClock& clock_;
  SimRig& rig_;
  const SimRunOptions& options_;
  size_t n_;
  SimReport report_;

  std::array<AxisSetpoint, kDefaultMaxAxes> setpoints_{};
  std::array<AxisSetpoint, kDefaultMaxAxes> previous_{};
  std::array<int32_t, kDefaultMaxAxes> first_{};
  std::array<AxisSetpoint, kDefaultMaxAxes> at_request_{};
  bool have_previous_ = false;

  size_t next_fault_ = 0;
  bool starving_ = false;
  uint64_t feed_resumes_at_ = 0;
  SourceState last_state_ = SourceState::kRunning;

  bool stop_requested_ = false;
  bool at_rest_ = false;
  std::vector<bool> dead_;
  int failed_axis_ = -1;
  std::string failure_;
  uint64_t failure_tick_ = 0;

  bool trigger_on_ = false;
  bool in_dwell_ = false;
};

SimReport Runner::Run() {
  const uint64_t bound = TickBound(program_, faults_, source_.program_ticks());
  uint64_t tick = 0;
  for (;; ++tick) {
    if (tick >= bound) {
      Fail("the run did not finish within " + std::to_string(bound) + " ticks (the runtime was " +
           SourceStateName(last_state_) + "); ended it");
      break;
    }
    if (!Tick(tick)) {
      ++tick;
      break;
    }
    if (options_.progress != nullptr) options_.progress->Update(tick + 1);
  }
  if (options_.progress != nullptr) options_.progress->Finish();
  Finish(tick);
  return std::move(report_);
}

bool Runner::Tick(uint64_t tick) {
  const Status waited = clock_.WaitForTick(tick);
  if (!waited.ok()) {
    Fail("the tick clock failed at tick " + std::to_string(tick) + ": " + waited.name());
    return false;
  }
  rig_.gpio().set_time_ns(TickInstantNs(tick, program_.tick_hz));

  while (next_fault_ < faults_.size() && faults_[next_fault_].at_tick <= tick) {
    ApplyFault(faults_[next_fault_++], tick);
  }
  if (starving_ && tick >= feed_resumes_at_) {
    source_.SetFeeding(true);
    starving_ = false;
  }
  if (!stop_requested_) CheckStopInputs(tick);
  if (report_.outcome == SimOutcome::kError) return false;

  const Span<AxisSetpoint> out(setpoints_.data(), n_);
  const Result<TickStatus> next = source_.Next(out);
  if (!next.ok()) {
    std::string detail = source_.last_error();
    Fail("the runtime failed at tick " + std::to_string(tick) + ": " + next.status().name() +
         (detail.empty() ? "" : " (" + detail + ")"));
    return false;
  }
  const TickStatus status = *next;
  const SourceState state = status.state;
  if (state == SourceState::kUnderrun && last_state_ != SourceState::kUnderrun) {
    Event(SimEvent::Kind::kUnderrunBegin, tick, "underrun");
  }
  if (state != SourceState::kUnderrun && last_state_ == SourceState::kUnderrun) {
    Event(SimEvent::Kind::kUnderrunEnd, tick, "fed again");
  }
  last_state_ = state;

  for (size_t i = 0; i < n_; ++i) {
    AxisRunSummary& summary = report_.axes[i];
    if (!have_previous_) first_[i] = setpoints_[i].position;
    if (have_previous_) {
      const int64_t change = static_cast<int64_t>(setpoints_[i].position) - previous_[i].position;
      summary.setpoint_path_counts += static_cast<uint64_t>(std::llabs(change));
      if (report_.stop && !at_rest_) {
        AxisStop& stop = report_.stop->axes[i];
        stop.max_step_counts = std::max<int32_t>(stop.max_step_counts, static_cast<int32_t>(std::llabs(change)));
      }
    }
    summary.net_setpoint_change = static_cast<int64_t>(setpoints_[i].position) - first_[i];
  }
  if (!have_previous_) {
    for (size_t i = 0; i < n_; ++i) rig_.PowerUp(i, setpoints_[i].position);
    for (size_t i = 0; i < n_; ++i) {
      if (!rig_.enable_output(i).Set(true).ok()) {
        Fail("the enable output of axis " + Quoted(program_.axes[i].name) + " could not be driven");
        return false;
      }
    }
  }
  have_previous_ = true;
  previous_ = setpoints_;

  for (size_t i = 0; i < n_; ++i) {
    if (dead_[i]) continue;
    const Span<const AxisSetpoint> one(setpoints_.data() + i, 1);
    if (!rig_.sink(i).Write(tick, one).ok()) AxisFailed(i, tick);
  }
  Trigger(tick, status.trigger && !stop_requested_);
  if (report_.outcome == SimOutcome::kError) return false;
  TrackDwell(tick, status.dwell);

  TraceRow row;
  row.tick = tick;
  row.move = status.move;
  row.dwell = status.dwell;
  row.state = state;
  row.trigger = trigger_on_;
  row.axis_count = n_;
  for (size_t i = 0; i < n_; ++i) {
    TraceAxis& a = row.axes[i];
    a.setpoint = setpoints_[i].position;
    a.feed_forward = FeedForwardCountsPerTick(setpoints_[i]);
    a.actual = rig_.position(i);
    a.actual_velocity = rig_.velocity(i);
    a.actual_acceleration = rig_.acceleration(i);
    a.following_error = a.setpoint - a.actual;
    if (!dead_[i]) {
      report_.axes[i].max_following_error =
          std::max(report_.axes[i].max_following_error, std::fabs(a.following_error));
    }
  }
  for (TraceSink* sink : options_.sinks) sink->Row(row);

  rig_.AdvanceTick(tick);
  for (size_t i = 0; i < n_; ++i) {
    if (!dead_[i] && rig_.is_stepper(i) && !rig_.Failure(i).empty()) AxisFailed(i, tick);
  }

  if (state == SourceState::kStopped && !at_rest_) {
    at_rest_ = true;
    if (report_.stop) report_.stop->rest_tick = tick;
    Event(SimEvent::Kind::kAtRest, tick, "at rest");
  }
  if (report_.outcome == SimOutcome::kError) return false;
  return state != SourceState::kFinished && state != SourceState::kStopped;
}

void Runner::ApplyFault(const Fault& fault, uint64_t tick) {
  const std::string axis = fault.axis >= 0 ? program_.axes[fault.axis].name : "";
  switch (fault.type) {
    case FaultType::kEstop:
      rig_.gpio().input("estop")->SetActive(true);
      Event(SimEvent::Kind::kFault, tick, "e-stop");
      break;
    case FaultType::kLimit:
      rig_.gpio().input("limit." + axis)->SetActive(true);
      Event(SimEvent::Kind::kFault, tick, "limit " + axis);
      break;
    case FaultType::kDriveTimeout:
      rig_.servo(fault.axis)->StopAnswering();
      Event(SimEvent::Kind::kFault, tick, "timeout " + axis);
      break;
    case FaultType::kDriveError:
      rig_.servo(fault.axis)->RaiseFault(fault.message);
      Event(SimEvent::Kind::kFault, tick, "drive error " + axis);
      break;
    case FaultType::kStarve: {
      source_.SetFeeding(false);
      starving_ = true;
      feed_resumes_at_ = std::max(feed_resumes_at_, tick + fault.duration_ticks);
      char label[48];
      std::snprintf(label, sizeof label, "starve %g s", fault.duration_s);
      Event(SimEvent::Kind::kFault, tick, label);
      break;
    }
  }
}

void Runner::CheckStopInputs(uint64_t tick) {
  const Result<bool> estop = rig_.estop_input().Read();
  if (!estop.ok()) {
    RequestStop("e-stop input unreadable", tick);
    return;
  }
  if (*estop) {
    RequestStop("e-stop", tick);
    return;
  }
  for (size_t i = 0; i < n_; ++i) {
    const Result<bool> limit = rig_.limit_input(i).Read();
    if (!limit.ok() || *limit) {
      RequestStop(std::string(limit.ok() ? "limit switch" : "unreadable limit switch") +
                      " on axis " + Quoted(program_.axes[i].name),
                  tick);
      return;
    }
  }
}

void Runner::RequestStop(const std::string& cause, uint64_t tick) {
  if (stop_requested_) return;
  stop_requested_ = true;
  const Status status = source_.RequestStop();
  if (!status.ok()) {
    Fail("the runtime refused the controlled stop (" + cause + "): " + status.name());
    return;
  }
  StopReport stop;
  stop.cause = cause;
  stop.request_tick = tick;
  stop.axes.resize(n_);
  at_request_ = previous_;
  report_.stop = stop;
  Event(SimEvent::Kind::kStopRequest, tick, "stop: " + cause);
}

void Runner::AxisFailed(size_t axis, uint64_t tick) {
  dead_[axis] = true;
  if (failed_axis_ < 0) {
    failed_axis_ = static_cast<int>(axis);
    failure_tick_ = tick;
    std::string what = rig_.Failure(axis);
    if (what.empty()) what = "did not accept the setpoint";
    failure_ = "axis " + Quoted(program_.axes[axis].name) + ": " +
               (rig_.is_stepper(axis) ? "" : "drive ") + what + " at " +
               Seconds(tick, program_.tick_hz);
  }
  RequestStop("drive of axis " + Quoted(program_.axes[axis].name) + " failed", tick);
}

void Runner::Trigger(uint64_t tick, bool on) {
  if (on == trigger_on_) return;
  if (!rig_.trigger_output().Set(on).ok()) {
    Fail("the trigger output could not be driven");
    return;
  }
  trigger_on_ = on;
  if (on) {
    ++report_.trigger_pulses;
    Event(SimEvent::Kind::kTrigger, tick, "trigger");
  }
}

void Runner::TrackDwell(uint64_t tick, bool dwelling) {
  if (dwelling && !in_dwell_) report_.dwells.push_back(TickRange{tick, tick});
  if (dwelling) report_.dwells.back().last = tick;
  in_dwell_ = dwelling;
}

void Runner::Finish(uint64_t ticks) {
  // After a stop, a failure or an error the drives are disabled (the stop came first, so the
  // axes are at rest); a completed program leaves them enabled, holding position.
  if (report_.stop || report_.outcome == SimOutcome::kError) {
    for (size_t i = 0; i < n_; ++i) {
      // Best effort on the way out: a line that cannot be driven changes nothing now.
      rig_.enable_output(i).Set(false).IgnoreError();
    }
  }
  report_.ticks = ticks;
  report_.underrun_ticks = source_.underrun_ticks();
  const uint32_t hz = program_.tick_hz;
  for (size_t i = 0; i < n_; ++i) {
    AxisRunSummary& summary = report_.axes[i];
    if (FakeServoDrive* servo = rig_.servo(i)) summary.saturated_ticks = servo->saturated_ticks();
    if (FakeStepper* stepper = rig_.stepper(i)) {
      summary.forward_steps = stepper->forward_steps();
      summary.backward_steps = stepper->backward_steps();
      summary.peak_step_hz = stepper->peak_step_hz();
    }
  }
  if (report_.stop) {
    StopReport& stop = *report_.stop;
    if (!at_rest_) stop.rest_tick = ticks == 0 ? 0 : ticks - 1;
    for (size_t i = 0; i < n_; ++i) {
      const SimAxis& axis = program_.axes[i];
      AxisStop& a = stop.axes[i];
      const double cpu = axis.counts_per_unit;
      a.velocity_at_request = FeedForwardCountsPerTick(at_request_[i]) * hz / cpu;
      a.rest_counts = previous_[i].position;
      a.rest_position = a.rest_counts / cpu;
      a.distance = std::fabs(static_cast<double>(a.rest_counts) - at_request_[i].position) / cpu;
      a.bound_distance = axis.a_max ? a.velocity_at_request * a.velocity_at_request / (2.0 * *axis.a_max)
                                    : std::numeric_limits<double>::infinity();
      a.step_bound_counts = axis.v_max ? *axis.v_max * cpu / hz : std::numeric_limits<double>::infinity();
    }
  }
  if (report_.outcome == SimOutcome::kError) return;

  std::string rest;
  if (report_.stop) {
    for (size_t i = 0; i < n_; ++i) {
      char item[96];
      std::snprintf(item, sizeof item, "%s%s %.3f %s", i ? ", " : "", program_.axes[i].name.c_str(),
                    report_.stop->axes[i].rest_position, program_.axes[i].unit.c_str());
      rest += item;
    }
  }
  if (failed_axis_ >= 0) {
    report_.outcome = SimOutcome::kDriveFailed;
    report_.message = failure_ + "; the other axes came to a controlled stop at " +
                      Seconds(report_.stop->rest_tick, hz) + " (" + rest + ")";
  } else if (report_.stop) {
    report_.outcome = SimOutcome::kStopped;
    report_.message = report_.stop->cause + " at " + Seconds(report_.stop->request_tick, hz) +
                      ": every axis at rest at " + Seconds(report_.stop->rest_tick, hz) + " (" +
                      rest + ")";
  } else {
    report_.outcome = SimOutcome::kCompleted;
    report_.message = "completed " + std::to_string(ticks) + " ticks (" +
                      Seconds(ticks == 0 ? 0 : ticks - 1, hz) + ")";
    if (report_.underrun_ticks > 0) {
      report_.message += ", " + std::to_string(report_.underrun_ticks) + " ticks underrun";
    }
  }
}

}  // namespace

SimReport RunSimulation(const SimProgram& program, const std::vector<Fault>& faults,
                        TickSource& source, TickClock& clock, SimRig& rig,
                        const SimRunOptions& options) {
  Runner runner(program, faults, source, clock, rig, options);
  return runner.Run();
}

}  // namespace glidepath::host
