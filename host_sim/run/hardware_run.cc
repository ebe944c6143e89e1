// RunOnHardware: start at the plan's start, stream, trigger, watch the inputs, finish, stop.
#include "glidepath/host/run/hardware_run.h"

#include <utility>

namespace glidepath::host {

namespace {

HardwareRunReport Ended(HardwareRunReport report, HardwareOutcome outcome, std::string message) {
  report.outcome = outcome;
  report.message = std::move(message);
  return report;
}

// The first input asking for a stop, or "" when none does. A limit switch counts while its axis
// moves toward it: an axis that starts on its switch (homed there) or backs off it may move.
std::string StopCause(drivers::HardwareRig& rig, const std::vector<std::string>& axis_names,
                      const std::vector<AxisSetpoint>& setpoints) {
  if (DigitalInput* estop = rig.estop()) {
    const Result<bool> pressed = estop->Read();
    if (!pressed.ok()) return "e-stop input unreadable (" + rig.error() + "), taken as an e-stop";
    if (*pressed) return "e-stop";
  }
  for (size_t axis = 0; axis < axis_names.size(); ++axis) {
    for (int end = 0; end < 2; ++end) {
      DigitalInput* limit = end == 0 ? rig.limit_min(axis) : rig.limit_max(axis);
      if (limit == nullptr) continue;
      const int32_t velocity = setpoints[axis].velocity.raw();
      const bool toward = end == 0 ? velocity < 0 : velocity > 0;
      const Result<bool> hit = limit->Read();
      const std::string which = std::string(end == 0 ? "min" : "max") + " limit switch of axis \"" + axis_names[axis] + "\"";
      if (!hit.ok()) return which + " unreadable (" + rig.error() + "), taken as an e-stop";
      if (*hit && toward) return which;
    }
  }
  return "";
}

}  // namespace

const char* HardwareOutcomeName(HardwareOutcome outcome) {
  switch (outcome) {
    case HardwareOutcome::kCompleted: return "completed";
    case HardwareOutcome::kStopped: return "stopped";
    case HardwareOutcome::kDeviceFailed: return "device failed";
    case HardwareOutcome::kError: return "error";
  }
  return "unknown";
}

int HardwareExitCode(HardwareOutcome outcome) {
  switch (outcome) {
    case HardwareOutcome::kCompleted: return 0;
    case HardwareOutcome::kStopped: return 3;
    case HardwareOutcome::kDeviceFailed: return 4;
    case HardwareOutcome::kError: return 5;
  }
  return 5;
}

HardwareRunReport RunOnHardware(TickSource& source, TickClock& clock, drivers::HardwareRig& rig,
                                const std::vector<std::string>& axis_names, uint64_t max_stop_ticks) {
  HardwareRunReport report;
  std::vector<AxisSetpoint> setpoints(source.axis_count());
  const Span<AxisSetpoint> out(setpoints.data(), setpoints.size());
  const Span<const AxisSetpoint> in(setpoints.data(), setpoints.size());
  const uint64_t bound = source.program_ticks() + max_stop_ticks;
  std::string stop_cause;
  bool trigger_on = false;

  for (uint64_t tick = 0;; ++tick) {
    const Result<TickStatus> status = source.Next(out);
    if (!status.ok()) {
      rig.Stop();
      return Ended(report, HardwareOutcome::kError,
                   "the runtime failed at tick " + std::to_string(tick) + ": " + source.last_error());
    }
    if (tick == 0) {
      std::vector<int32_t> start;
      for (const AxisSetpoint& s : setpoints) start.push_back(s.position);
      if (!rig.Start(Span<const int32_t>(start.data(), start.size())).ok()) {
        rig.Stop();
        return Ended(report, HardwareOutcome::kDeviceFailed, rig.error());
      }
    }
    if (!clock.WaitForTick(tick).ok()) {
      rig.Stop();
      return Ended(report, HardwareOutcome::kError, "the tick clock failed at tick " + std::to_string(tick));
    }
    if (!rig.sink().Write(tick, in).ok()) {
      rig.Stop();
      return Ended(report, HardwareOutcome::kDeviceFailed, rig.error());
    }
    report.ticks = tick + 1;

    // The trigger never fires once a stop is requested.
    const bool trigger = status->trigger && stop_cause.empty();
    if (DigitalOutput* output = rig.trigger(); output != nullptr && trigger != trigger_on) {
      if (!output->Set(trigger).ok()) {
        rig.Stop();
        return Ended(report, HardwareOutcome::kDeviceFailed, "camera trigger: " + rig.error());
      }
      if (trigger) ++report.trigger_pulses;
      trigger_on = trigger;
    }

    if (stop_cause.empty()) {
      stop_cause = StopCause(rig, axis_names, setpoints);
      if (!stop_cause.empty()) {
        report.stop_request_tick = tick;
        if (!source.RequestStop().ok()) {
          rig.Stop();
          return Ended(report, HardwareOutcome::kError, stop_cause + ", and the runtime could not stop: " +
                                                            source.last_error());
        }
      }
    }

    if (status->state == SourceState::kFinished || status->state == SourceState::kStopped) break;
    if (tick >= bound) {
      rig.Stop();
      return Ended(report, HardwareOutcome::kError,
                   "the run did not end within " + std::to_string(bound) + " ticks");
    }
  }

  if (!rig.Finish().ok()) {
    rig.Stop();
    return Ended(report, HardwareOutcome::kDeviceFailed, rig.error());
  }
  rig.Stop();
  if (!stop_cause.empty()) {
    return Ended(report, HardwareOutcome::kStopped,
                 stop_cause + " at tick " + std::to_string(report.stop_request_tick) + ": the axes came to rest at tick " +
                     std::to_string(report.ticks - 1));
  }
  return Ended(report, HardwareOutcome::kCompleted, "completed " + std::to_string(report.ticks) + " ticks");
}

}  // namespace glidepath::host
