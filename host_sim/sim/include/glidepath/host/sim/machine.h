// Machine: the one device interface the runtime loop drives, whether fakes or a hardware rig.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <string>
#include <vector>

#include "glidepath/base/result.h"
#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/devices/setpoint.h"

namespace glidepath::host {

enum class LimitEnd : uint8_t { kMin, kMax };

// What a scope on one motor shows, in counts, counts/s and counts/s^2 (a machine without
// feedback reports the last setpoint it was sent, at rest). A simulated axis with a resonance
// also shows its load (the mass on the spring), in counts.
struct MotorState {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  bool has_load = false;
  double load_position = 0.0;
};

// Implemented by SimRig (the fakes), by the CLI's adapter of the drivers' HardwareRig (Modbus,
// GPIO), and by ScriptedFaults (a wrapper around either). The loop calls, per tick:
// BeginTick, the inputs, Start (tick 0 only), Write, SetTrigger, EndTick; at the end Finish (a
// completed program) and Disable (always). Not thread-safe.
class Machine {
 public:
  virtual ~Machine() = default;

  virtual size_t axis_count() const = 0;

  // The tick's instant has come (the fakes' line timestamps; scripted faults due now, whose
  // labels are appended to `fault_labels` for the plot).
  virtual void BeginTick(uint64_t tick, std::vector<std::string>* fault_labels) = 0;

  // Readies every axis at the plan's start, tick 0's setpoints, and enables the drives: a
  // drive that stands elsewhere refuses before it is enabled.
  // Returns: kOk; kUnavailable (error() says which device and why; nothing was enabled).
  virtual Status Start(Span<const AxisSetpoint> start) = 0;

  // Inputs. Returns: the level (true: pressed / on the switch; a machine without the line says
  // false); a non-ok status when the line cannot be read (the loop takes it as an e-stop).
  virtual Result<bool> ReadEstop() = 0;
  virtual Result<bool> ReadLimit(size_t axis, LimitEnd end) = 0;

  // The tick's setpoints, one per axis; `live[i]` false: axis i failed earlier and is not
  // written (its drive holds). Returns: kOk; kUnavailable when a drive failed now:
  // AxisFailure(i) names each failed axis (a machine whose failure takes every axis, as one
  // Modbus link, names them all).
  virtual Status Write(uint64_t tick, Span<const AxisSetpoint> setpoints, const std::vector<bool>& live) = 0;

  // The camera trigger. Returns: kOk (also for a machine without one); kUnavailable.
  virtual Status SetTrigger(bool on) = 0;

  // The tick is over (the fakes' motors follow for one tick; a stepper may stall).
  virtual void EndTick(uint64_t tick) = 0;

  // The axis's device failure, "" while it works.
  virtual std::string AxisFailure(size_t axis) const = 0;

  virtual MotorState Motor(size_t axis) const = 0;

  // After the last tick of a completed program: the drives settle on the last setpoint.
  // Returns: kOk; kUnavailable (error()).
  virtual Status Finish() = 0;

  // Best effort, at the end of every run: the drives are disabled. Problems go to error().
  virtual void Disable() = 0;

  // The machine's first failure, one line ("" when none): Start's refusal, a Modbus fault.
  virtual std::string error() const = 0;
};

}  // namespace glidepath::host
