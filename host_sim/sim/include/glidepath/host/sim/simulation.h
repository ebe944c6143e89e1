// The runtime loop: one function that runs every tick of `sim`, `sim --realtime` and `run`, over a
// Machine (the fakes, a hardware rig, either under scripted faults) on a virtual or a real clock.
#pragma once

#include <stdint.h>

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/devices/tick_clock.h"
#include "glidepath/host/fakes/realtime_clock.h"
#include "glidepath/host/sim/faults.h"
#include "glidepath/host/sim/machine.h"
#include "glidepath/host/sim/progress_line.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/sim_rig.h"
#include "glidepath/host/sim/tick_source.h"
#include "glidepath/host/sim/trace.h"

namespace glidepath::host {

// How a run ended, for every command that runs ticks (the one outcome type).
enum class SimOutcome {
  kCompleted,    // the program ran to its last tick (and the drives settled)
  kStopped,      // an e-stop, a limit switch or a signal brought the axes to a controlled stop
  kDriveFailed,  // a drive stopped answering or faulted; it holds, the others were stopped
  kError,        // the runtime, the clock (a tick too late) or an output line failed, or the run did not finish
  kInterrupted,  // virtual time only: a signal ended the run at once (nothing moves to stop)
};

const char* SimOutcomeName(SimOutcome outcome);

// The one map to exit statuses: 0 completed, 3 stopped, 4 a device failed, 5 the runtime
// failed; interrupted 128 + the signal (130 for SIGINT, 143 for SIGTERM). 2 stays bad input.
int RunExitStatus(SimOutcome outcome, int signal = 0);

// Signals received so far. The handler (run/stop_signals.h) only counts them: lock-free atomics.
struct SignalCounter {
  std::atomic<int> count{0};
  std::atomic<int> first{0};  // the signal number of the first
  std::atomic<int> last{0};
};

// "SIGINT", "SIGTERM", "SIGHUP", else "signal N".
std::string SignalName(int signal);

// One axis in a controlled stop, in the axis's units.
struct AxisStop {
  double velocity_at_request = 0.0;  // units/s, from the last setpoint's feed-forward
  double distance = 0.0;             // |rest - position at the request|
  double bound_distance = 0.0;       // v^2 / (2 a_max): no stop within a_max can be shorter
  double rest_position = 0.0;
  int32_t rest_counts = 0;
  int32_t max_step_counts = 0;       // largest setpoint change in one tick during the stop
  double step_bound_counts = 0.0;    // one tick at v_max (infinite without v_max)
};

struct StopReport {
  std::string cause;          // "e-stop", "limit switch on axis \"slide\"", "drive of axis ..."
  uint64_t request_tick = 0;  // the tick whose inputs asked for the stop
  uint64_t rest_tick = 0;     // the first tick at rest
  std::vector<AxisStop> axes;
};

// Something the plot marks: a fault, the stop, a trigger pulse, an underrun.
struct SimEvent {
  enum class Kind { kFault, kStopRequest, kAtRest, kTrigger, kUnderrunBegin, kUnderrunEnd };
  Kind kind;
  uint64_t tick = 0;
  std::string label;
};

struct TickRange {
  uint64_t first = 0;  // inclusive
  uint64_t last = 0;   // inclusive
};

struct AxisRunSummary {
  double max_following_error = 0.0;  // counts
  uint64_t saturated_ticks = 0;      // servo: ticks in which a drive limit acted
  uint64_t forward_steps = 0;        // stepper
  uint64_t backward_steps = 0;
  double peak_step_hz = 0.0;
  int64_t net_setpoint_change = 0;   // last setpoint - first, counts
  uint64_t setpoint_path_counts = 0; // sum over ticks of |setpoint change|
  // An axis with a resonance (ResidualVibrationMeter): per planned move, the largest
  // |load - motor| (counts) once its setpoint settled after the move's end, until the next move
  // started (the last move: and the settle window watched after the program); nullopt for a
  // move with no such tick (no dwell before the next move). The largest of them.
  bool has_resonance = false;
  std::vector<std::optional<double>> residual_vibration_per_move;
  std::optional<double> residual_vibration;
};

struct SimReport {
  SimOutcome outcome = SimOutcome::kCompleted;
  std::string message;         // what ended the run, one line
  uint64_t ticks = 0;          // ticks simulated
  uint64_t underrun_ticks = 0;
  uint64_t trigger_pulses = 0;
  std::optional<StopReport> stop;
  std::vector<AxisRunSummary> axes;
  std::vector<SimEvent> events;
  std::vector<TickRange> dwells;  // ticks on which the program held in a dwell
  // The ticks every drive accepted, from tick 0 up to the first failure, and their FNV-1a (the
  // plan's stream_fnv1a64 when the program completed).
  uint64_t streamed_ticks = 0;
  std::string streamed_fnv1a64;
  int signal = 0;               // the signal that ended the run (0: none)
  uint64_t settle_ticks = 0;    // ticks the loads were watched after a completed program
};

// `source` through the fakes of `plants` in virtual time, without faults or trace sinks: the
// report alone (e.g. each axis's ResidualVibration, for comparing plans of one scenario).
SimReport SimulateOnFakes(const SimProgram& program, const PlantConfig& plants, TickSource& source);

// The axis's residual vibration in its units (the largest over the moves: what an input
// shaper is judged by), or nullopt for an axis without a resonance or without a settled tick.
std::optional<double> ResidualVibration(const SimProgram& program, const SimReport& report,
                                        size_t axis);

struct SimRunOptions {
  std::vector<TraceSink*> sinks;
  ProgressLine* progress = nullptr;
  // Signals to answer (nullptr: none). On a real clock the first requests the controlled stop
  // and a second one, or one during any stop, holds at once; in virtual time one ends the run
  // (kInterrupted).
  const SignalCounter* signals = nullptr;
  // The real clock when there is one: its lateness is checked against max_late_ns (0: off).
  const RealtimeClock* realtime = nullptr;
  int64_t max_late_ns = 0;
  uint64_t extra_ticks = 0;  // added to the run's bound (the scripted starves)
};

// THE loop. Runs until the source finishes or stops at rest, every axis failed, a signal holds,
// or the run exceeds its bound (the program's ticks + extra_ticks + twice the longest stop +
// one second: nothing hangs it). Per tick: BeginTick (scripted faults due); the signals; read
// e-stop and limits (a read failure counts as an e-stop; a limit switch counts while its axis
// moves toward it or stands still on it) and request the controlled stop once; take the
// source's setpoints; on tick 0 start the machine there; wait for the clock (too late: a
// controlled stop, kError); write every live axis (a failed axis holds and the others stop
// under control); the trigger as the source says (never once a stop is requested); the trace
// row; EndTick. At the end: Finish (completed) and Disable (always).
SimReport RunLoop(const SimProgram& program, TickSource& source, TickClock& clock, Machine& machine,
                  const SimRunOptions& options);

// RunLoop over the fakes with the scenario's faults played into them (ScriptedFaults).
SimReport RunSimulation(const SimProgram& program, const std::vector<Fault>& faults,
                        TickSource& source, TickClock& clock, SimRig& rig,
                        const SimRunOptions& options);

}  // namespace glidepath::host
