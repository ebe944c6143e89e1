// The runtime loop: one tick at a time over any Machine; the stop, failures, signals, the report.
#include "glidepath/host/sim/simulation.h"

#include <signal.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "glidepath/base/assert.h"
#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/sim/residual_vibration.h"
#include "glidepath/host/sim/scripted_faults.h"

namespace glidepath::host {

const char* SimOutcomeName(SimOutcome outcome) {
  switch (outcome) {
    case SimOutcome::kCompleted: return "completed";
    case SimOutcome::kStopped: return "stopped";
    case SimOutcome::kDriveFailed: return "drive_failed";
    case SimOutcome::kError: return "error";
    case SimOutcome::kInterrupted: return "interrupted";
  }
  return "unknown";
}

int RunExitStatus(SimOutcome outcome, int signal) {
  switch (outcome) {
    case SimOutcome::kCompleted: return 0;
    case SimOutcome::kStopped: return 3;
    case SimOutcome::kDriveFailed: return 4;
    case SimOutcome::kError: return 5;
    case SimOutcome::kInterrupted: return 128 + (signal > 0 ? signal : SIGINT);
  }
  return 5;
}

std::string SignalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signal);
  }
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

// The longest a run may take: the program, the extra ticks, the longest stop twice over, 1 s.
uint64_t TickBound(const SimProgram& program, uint64_t extra_ticks, uint64_t program_ticks) {
  double longest_stop_s = 0.0;
  for (const SimAxis& axis : program.axes) {
    const double stop_s = axis.v_max && axis.a_max ? *axis.v_max / *axis.a_max : 60.0;
    longest_stop_s = std::max(longest_stop_s, stop_s);
  }
  return program_ticks + extra_ticks +
         static_cast<uint64_t>(std::ceil(2.0 * longest_stop_s * program.tick_hz)) + program.tick_hz;
}

// The loop's state between ticks.
class Runner {
 public:
  Runner(const SimProgram& program, TickSource& source, TickClock& clock, Machine& machine,
         const SimRunOptions& options)
      : program_(program), source_(source), clock_(clock), machine_(machine), options_(options),
        n_(program.axes.size()), dead_(n_, false), failure_tick_(n_, 0), failure_(n_) {
    GLIDEPATH_ASSERT(n_ > 0 && n_ <= static_cast<size_t>(kDefaultMaxAxes));
    GLIDEPATH_ASSERT(source.axis_count() == n_ && machine.axis_count() == n_);
    report_.axes.resize(n_);
  }

  SimReport Run();

 private:
  bool Tick(uint64_t tick);  // false: the run ends
  bool AnswerSignals(uint64_t tick);
  void CheckStopInputs(uint64_t tick);
  void CheckLateness(uint64_t tick);
  void RequestStop(const std::string& cause, uint64_t tick);
  void CollectFailures(uint64_t tick);
  void AxisFailed(size_t axis, uint64_t tick);
  void WriteTick(uint64_t tick);
  void RecordRow(uint64_t tick, const TickStatus& status);
  void Trigger(uint64_t tick, bool on);
  void TrackDwell(uint64_t tick, bool dwelling);
  void TrackSetpoints();
  void Fail(const std::string& message) {
    report_.outcome = SimOutcome::kError;
    report_.message = message;
    failed_ = true;
  }
  void Event(SimEvent::Kind kind, uint64_t tick, std::string label) {
    report_.events.push_back(SimEvent{kind, tick, std::move(label)});
  }
  bool AllDead() const { return std::all_of(dead_.begin(), dead_.end(), [](bool d) { return d; }); }
  std::string RestList(const std::array<AxisSetpoint, kDefaultMaxAxes>& where) const;
  void Finish(uint64_t ticks);
  void FillStopReport(uint64_t ticks);
  std::string EndMessage(uint64_t ticks);

  const SimProgram& program_;
  TickSource& source_;
  TickClock& clock_;
  Machine& machine_;
  const SimRunOptions& options_;
  size_t n_;
  SimReport report_;

  std::array<AxisSetpoint, kDefaultMaxAxes> setpoints_{};
  std::array<AxisSetpoint, kDefaultMaxAxes> previous_{};
  std::array<AxisSetpoint, kDefaultMaxAxes> sent_{};  // per axis, the last setpoint it accepted
  std::array<int32_t, kDefaultMaxAxes> first_{};
  std::array<AxisSetpoint, kDefaultMaxAxes> at_request_{};
  bool have_previous_ = false;
  SourceState last_state_ = SourceState::kRunning;
  std::vector<std::string> fault_labels_;

  std::array<std::array<bool, 2>, kDefaultMaxAxes> homed_on_{};  // per axis, min and max
  bool failed_ = false;  // kError: the run ends with report_.message
  bool stop_requested_ = false;
  bool at_rest_ = false;
  std::vector<bool> dead_;
  std::vector<uint64_t> failure_tick_;
  std::vector<std::string> failure_;
  int first_failed_ = -1;

  int signals_seen_ = 0;  // the counter counts from the handlers' installation
  std::string signal_cause_;  // the signal that requested the stop
  std::string held_by_;       // a second signal: held at once
  uint64_t held_tick_ = 0;
  std::string late_;          // a tick too late: the stop's cause, and the run ends kError

  Fnv1a64 streamed_;
  bool streaming_ = true;  // every drive accepted every tick so far

  bool trigger_on_ = false;
  bool in_dwell_ = false;
};

SimReport Runner::Run() {
  const uint64_t bound = TickBound(program_, options_.extra_ticks, source_.program_ticks());
  uint64_t tick = 0;
  for (;; ++tick) {
    if (tick >= bound) {
      Fail("the run did not finish within " + std::to_string(bound) + " ticks (the runtime was " +
           SourceStateName(last_state_) + "); ended it");
      break;
    }
    if (!Tick(tick)) break;
    if (options_.progress != nullptr) options_.progress->Update(tick + 1);
  }
  if (options_.progress != nullptr) options_.progress->Finish();
  Finish(report_.ticks);
  return std::move(report_);
}

bool Runner::Tick(uint64_t tick) {
  fault_labels_.clear();
  machine_.BeginTick(tick, &fault_labels_);
  for (std::string& label : fault_labels_) Event(SimEvent::Kind::kFault, tick, std::move(label));
  if (!AnswerSignals(tick)) return false;
  if (!stop_requested_) CheckStopInputs(tick);
  if (failed_) return false;

  const Span<AxisSetpoint> out(setpoints_.data(), n_);
  const Result<TickStatus> next = source_.Next(out);
  if (!next.ok()) {
    const std::string detail = source_.last_error();
    Fail("the runtime failed at tick " + std::to_string(tick) + ": " + next.status().name() +
         (detail.empty() ? "" : " (" + detail + ")"));
    return false;
  }
  const TickStatus status = *next;
  if (status.state == SourceState::kUnderrun && last_state_ != SourceState::kUnderrun) {
    Event(SimEvent::Kind::kUnderrunBegin, tick, "underrun");
  }
  if (status.state != SourceState::kUnderrun && last_state_ == SourceState::kUnderrun) {
    Event(SimEvent::Kind::kUnderrunEnd, tick, "fed again");
  }
  last_state_ = status.state;
  TrackSetpoints();

  if (!have_previous_) {
    // Before the clock starts: connecting and enabling the drives is not a late tick.
    if (!machine_.Start(Span<const AxisSetpoint>(setpoints_.data(), n_)).ok()) {
      for (size_t i = 0; i < n_; ++i) {
        dead_[i] = true;
        failure_[i] = machine_.error();
      }
      first_failed_ = 0;
      return false;
    }
    sent_ = setpoints_;
  }
  have_previous_ = true;
  previous_ = setpoints_;

  const Status waited = clock_.WaitForTick(tick);
  if (!waited.ok()) {
    Fail("the tick clock failed at tick " + std::to_string(tick) + ": " + waited.name());
    return false;
  }
  CheckLateness(tick);

  WriteTick(tick);
  report_.ticks = tick + 1;
  Trigger(tick, status.trigger && !stop_requested_);
  if (failed_) return false;
  TrackDwell(tick, status.dwell);
  RecordRow(tick, status);

  machine_.EndTick(tick);
  CollectFailures(tick);
  if (AllDead()) return false;

  if (status.state == SourceState::kStopped && !at_rest_) {
    at_rest_ = true;
    if (report_.stop) report_.stop->rest_tick = tick;
    Event(SimEvent::Kind::kAtRest, tick, "at rest");
  }
  return status.state != SourceState::kFinished && status.state != SourceState::kStopped;
}

// Returns false when the run ends now (virtual time, or a second signal: hold).
bool Runner::AnswerSignals(uint64_t tick) {
  if (options_.signals == nullptr) return true;
  const int count = options_.signals->count.load();
  if (count == signals_seen_) return true;
  const bool one_more = count == signals_seen_ + 1;
  signals_seen_ = count;
  const int signal = options_.signals->last.load();
  report_.signal = signal;
  if (options_.realtime == nullptr) {
    report_.outcome = SimOutcome::kInterrupted;
    report_.message = SignalName(signal) + " at " + Seconds(tick, program_.tick_hz) + ": the simulation was interrupted";
    failed_ = true;
    report_.ticks = tick;
    return false;
  }
  if (!have_previous_) {  // before tick 0: nothing was started, nothing moved
    report_.outcome = SimOutcome::kStopped;
    report_.message = SignalName(signal) + " before the first tick: nothing moved";
    failed_ = true;
    report_.ticks = 0;
    return false;
  }
  if (one_more && !stop_requested_) {
    signal_cause_ = SignalName(signal);
    RequestStop(signal_cause_, tick);
    return true;
  }
  held_by_ = SignalName(signal);
  held_tick_ = tick;
  report_.ticks = tick;
  return false;
}

void Runner::CheckStopInputs(uint64_t tick) {
  const Result<bool> estop = machine_.ReadEstop();
  if (!estop.ok()) {
    RequestStop("e-stop input unreadable", tick);
    return;
  }
  if (*estop) {
    RequestStop("e-stop", tick);
    return;
  }
  for (size_t i = 0; i < n_; ++i) {
    // The axis's commanded direction: the last setpoint's feed-forward (at rest before tick 0).
    const int32_t velocity = have_previous_ ? previous_[i].velocity.raw() : 0;
    for (const LimitEnd end : {LimitEnd::kMin, LimitEnd::kMax}) {
      const size_t e = end == LimitEnd::kMin ? 0 : 1;
      const Result<bool> on = machine_.ReadLimit(i, end);
      const std::string name = std::string(e == 0 ? "min" : "max") + " limit switch on axis " + Quoted(program_.axes[i].name);
      if (!on.ok()) {
        RequestStop(name + " unreadable", tick);
        return;
      }
      // An axis homed on its switch (on it at tick 0, not moved since) may leave it; otherwise
      // moving onto the switch or standing on it stops the run, and only backing off is allowed.
      const bool toward = e == 0 ? velocity < 0 : velocity > 0;
      const bool away = e == 0 ? velocity > 0 : velocity < 0;
      if (!have_previous_) homed_on_[i][e] = *on;
      if (velocity != 0 || !*on) homed_on_[i][e] = false;
      if (*on && (toward || (!away && !homed_on_[i][e] && have_previous_))) {
        RequestStop(name, tick);
        return;
      }
    }
  }
}

void Runner::CheckLateness(uint64_t tick) {
  if (options_.realtime == nullptr) return;
  const int64_t late = options_.realtime->last_lateness_ns();
  // Within the limit (or with none) a late tick is only an overrun, counted by the clock.
  if (options_.max_late_ns <= 0 || late <= options_.max_late_ns || !late_.empty()) return;
  char text[160];
  std::snprintf(text, sizeof text, "tick %llu was %.3f ms late (the limit is %.3f ms, --max-late-ms)",
                static_cast<unsigned long long>(tick), static_cast<double>(late) / 1e6,
                static_cast<double>(options_.max_late_ns) / 1e6);
  late_ = text;
  if (!stop_requested_) RequestStop(late_, tick);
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

void Runner::WriteTick(uint64_t tick) {
  const Span<const AxisSetpoint> all(setpoints_.data(), n_);
  std::vector<bool> live(n_);
  for (size_t i = 0; i < n_; ++i) live[i] = !dead_[i];
  const bool accepted = machine_.Write(tick, all, live).ok();
  for (size_t i = 0; i < n_; ++i) {
    if (live[i] && machine_.AxisFailure(i).empty()) sent_[i] = setpoints_[i];
  }
  if (!accepted) CollectFailures(tick);
  if (!accepted || AllDead() || std::any_of(dead_.begin(), dead_.end(), [](bool d) { return d; })) streaming_ = false;
  if (streaming_) {
    for (size_t i = 0; i < n_; ++i) streamed_.UpdateInt32(setpoints_[i].position);
    ++report_.streamed_ticks;
  }
}

void Runner::CollectFailures(uint64_t tick) {
  for (size_t i = 0; i < n_; ++i) {
    if (!dead_[i] && !machine_.AxisFailure(i).empty()) AxisFailed(i, tick);
  }
}

void Runner::AxisFailed(size_t axis, uint64_t tick) {
  dead_[axis] = true;
  failure_[axis] = machine_.AxisFailure(axis);
  failure_tick_[axis] = tick;
  if (first_failed_ < 0) first_failed_ = static_cast<int>(axis);
  if (!AllDead()) RequestStop("drive of axis " + Quoted(program_.axes[axis].name) + " failed", tick);
}

void Runner::RecordRow(uint64_t tick, const TickStatus& status) {
  if (options_.sinks.empty()) return;
  TraceRow row;
  row.tick = tick;
  row.move = status.move;
  row.dwell = status.dwell;
  row.state = status.state;
  row.trigger = trigger_on_;
  row.axis_count = n_;
  for (size_t i = 0; i < n_; ++i) {
    TraceAxis& a = row.axes[i];
    const MotorState motor = machine_.Motor(i);
    a.setpoint = setpoints_[i].position;
    a.feed_forward = FeedForwardCountsPerTick(setpoints_[i]);
    a.actual = motor.position;
    a.actual_velocity = motor.velocity;
    a.actual_acceleration = motor.acceleration;
    a.following_error = a.setpoint - a.actual;
    a.has_load = motor.has_load;
    a.load = motor.load_position;
    if (!dead_[i]) {
      report_.axes[i].max_following_error =
          std::max(report_.axes[i].max_following_error, std::fabs(a.following_error));
    }
  }
  for (TraceSink* sink : options_.sinks) sink->Row(row);
}

void Runner::TrackSetpoints() {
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
}

void Runner::Trigger(uint64_t tick, bool on) {
  if (on == trigger_on_) return;
  if (!machine_.SetTrigger(on).ok()) {
    Fail("the trigger output could not be driven: " + machine_.error());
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

std::string Runner::RestList(const std::array<AxisSetpoint, kDefaultMaxAxes>& where) const {
  std::string rest;
  for (size_t i = 0; i < n_; ++i) {
    char item[96];
    std::snprintf(item, sizeof item, "%s%s %.3f %s", i ? ", " : "", program_.axes[i].name.c_str(),
                  where[i].position / program_.axes[i].counts_per_unit, program_.axes[i].unit.c_str());
    rest += item;
  }
  return rest;
}

void Runner::Finish(uint64_t ticks) {
  // A completed program: the drives settle on the last setpoint. Every run: then disabled.
  const bool completed = !failed_ && !report_.stop && first_failed_ < 0 && held_by_.empty();
  if (completed && !machine_.Finish().ok()) {
    for (size_t i = 0; i < n_; ++i) failure_[i] = machine_.error();
    first_failed_ = 0;
    std::fill(dead_.begin(), dead_.end(), true);
    std::fill(failure_tick_.begin(), failure_tick_.end(), ticks == 0 ? 0 : ticks - 1);
  }
  machine_.Disable();
  report_.underrun_ticks = source_.underrun_ticks();
  report_.streamed_fnv1a64 = streamed_.Hex();
  FillStopReport(ticks);
  if (failed_) return;  // the outcome and message are set
  report_.message = EndMessage(ticks);
}

void Runner::FillStopReport(uint64_t ticks) {
  if (!report_.stop) return;
  const uint32_t hz = program_.tick_hz;
  StopReport& stop = *report_.stop;
  if (!at_rest_) stop.rest_tick = ticks == 0 ? 0 : ticks - 1;
  for (size_t i = 0; i < n_; ++i) {
    const SimAxis& axis = program_.axes[i];
    AxisStop& a = stop.axes[i];
    const double cpu = axis.counts_per_unit;
    a.velocity_at_request = FeedForwardCountsPerTick(at_request_[i]) * hz / cpu;
    a.rest_counts = previous_[i].position;  // where the stream came to rest (a dead axis holds short of it)
    a.rest_position = a.rest_counts / cpu;
    a.distance = std::fabs(static_cast<double>(a.rest_counts) - at_request_[i].position) / cpu;
    a.bound_distance = axis.a_max ? a.velocity_at_request * a.velocity_at_request / (2.0 * *axis.a_max)
                                  : std::numeric_limits<double>::infinity();
    a.step_bound_counts = axis.v_max ? *axis.v_max * cpu / hz : std::numeric_limits<double>::infinity();
  }
}

std::string Runner::EndMessage(uint64_t ticks) {
  const uint32_t hz = program_.tick_hz;
  // Where the stream came to rest; where the drives were left when the run ended at once.
  const std::string rest = RestList(previous_);
  const std::string held = RestList(sent_);
  const std::string rest_at = report_.stop ? Seconds(report_.stop->rest_tick, hz) : "";
  if (first_failed_ >= 0) {
    report_.outcome = SimOutcome::kDriveFailed;
    const size_t f = static_cast<size_t>(first_failed_);
    // One failure that took every axis (one Modbus link, a refused start): its own message.
    const bool whole = std::all_of(failure_.begin(), failure_.end(), [&](const std::string& m) { return m == failure_[f]; }) && n_ > 0 &&
                       std::all_of(dead_.begin(), dead_.end(), [](bool d) { return d; });
    // What went wrong on the way out (a dead drive that could not be disabled either), after it.
    const std::string after = machine_.error();
    const std::string disabling =
        after.size() > failure_[f].size() && after.compare(0, failure_[f].size(), failure_[f]) == 0
            ? after.substr(failure_[f].size())
            : "";
    if (whole && ticks == 0) return failure_[f] + " (nothing moved)" + disabling;
    if (whole) {
      return failure_[f] + " at " + Seconds(failure_tick_[f], hz) + "; every axis holds (" + held + ")" + disabling;
    }
    return "axis " + Quoted(program_.axes[f].name) + ": " + failure_[f] + " at " + Seconds(failure_tick_[f], hz) +
           "; the other axes came to a controlled stop at " + rest_at + " (" + rest + ")";
  }
  if (!held_by_.empty()) {
    report_.outcome = late_.empty() ? SimOutcome::kStopped : SimOutcome::kError;
    const std::string first = report_.stop ? report_.stop->cause + " at " + Seconds(report_.stop->request_tick, hz) + ", then " : "";
    return first + held_by_ + " at " + Seconds(held_tick_, hz) + " while stopping: held at once, every axis at " +
           Seconds(held_tick_ == 0 ? 0 : held_tick_ - 1, hz) + " (" + held + ")";
  }
  if (!late_.empty()) {
    report_.outcome = SimOutcome::kError;
    return "the runtime fell behind: " + late_ + "; every axis at rest at " + rest_at + " (" + rest + ")";
  }
  if (report_.stop) {
    report_.outcome = SimOutcome::kStopped;
    return report_.stop->cause + " at " + Seconds(report_.stop->request_tick, hz) + ": every axis at rest at " +
           rest_at + " (" + rest + ")";
  }
  report_.outcome = SimOutcome::kCompleted;
  std::string message = "completed " + std::to_string(ticks) + " ticks (" + Seconds(ticks == 0 ? 0 : ticks - 1, hz) + ")";
  if (report_.underrun_ticks > 0) message += ", " + std::to_string(report_.underrun_ticks) + " ticks underrun";
  return message;
}

}  // namespace

SimReport RunLoop(const SimProgram& program, TickSource& source, TickClock& clock, Machine& machine,
                  const SimRunOptions& options) {
  Runner runner(program, source, clock, machine, options);
  return runner.Run();
}

SimReport SimulateOnFakes(const SimProgram& program, const PlantConfig& plants,
                          TickSource& source) {
  FakeClock clock(program.tick_hz);
  SimRig rig(program, plants);
  return RunSimulation(program, {}, source, clock, rig, SimRunOptions{});
}

std::optional<double> ResidualVibration(const SimProgram& program, const SimReport& report,
                                        size_t axis) {
  const std::optional<double>& counts = report.axes.at(axis).residual_vibration;
  if (!counts) return std::nullopt;
  return *counts / program.axes.at(axis).counts_per_unit;
}

SimReport RunSimulation(const SimProgram& program, const std::vector<Fault>& faults,
                        TickSource& source, TickClock& clock, SimRig& rig,
                        const SimRunOptions& options) {
  ScriptedFaults machine(rig, faults, program, source);
  SimRunOptions with_starves = options;
  for (const Fault& f : faults) with_starves.extra_ticks += f.duration_ticks;
  std::optional<ResidualVibrationMeter> meter;
  if (rig.has_loads()) {
    meter.emplace(program.axes.size());
    with_starves.sinks.push_back(&*meter);
  }
  SimReport report = RunLoop(program, source, clock, machine, with_starves);
  if (meter) {
    std::vector<double> settle_peaks(program.axes.size(), 0.0);
    for (size_t i = 0; i < program.axes.size(); ++i) settle_peaks[i] = rig.settle_peak(i);
    report.settle_ticks = rig.settle_ticks();
    meter->Finish(settle_peaks, report.settle_ticks > 0, &report);
  }
  // The fakes' own counts (RunLoop sees the wrapper, not the rig).
  for (size_t i = 0; i < program.axes.size(); ++i) {
    AxisRunSummary& summary = report.axes[i];
    if (FakeServoDrive* servo = rig.servo(i)) summary.saturated_ticks = servo->saturated_ticks();
    if (FakeStepper* stepper = rig.stepper(i)) {
      summary.forward_steps = stepper->forward_steps();
      summary.backward_steps = stepper->backward_steps();
      summary.peak_step_hz = stepper->peak_step_hz();
    }
  }
  return report;
}

}  // namespace glidepath::host
