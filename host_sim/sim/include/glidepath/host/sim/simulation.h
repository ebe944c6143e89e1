// Simulation: the tick loop that runs a TickSource against the fake machine, with scripted faults.
#pragma once

#include <stdint.h>

#include <optional>
#include <string>
#include <vector>

#include "glidepath/devices/tick_clock.h"
#include "glidepath/host/sim/faults.h"
#include "glidepath/host/sim/progress_line.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/sim_rig.h"
#include "glidepath/host/sim/tick_source.h"
#include "glidepath/host/sim/trace.h"

namespace glidepath::host {

enum class SimOutcome {
  kCompleted,    // the program ran to its last tick
  kStopped,      // an e-stop or a limit switch brought the axes to a controlled stop
  kDriveFailed,  // a drive stopped answering or faulted; the others were stopped, the run ended
  kError,        // the runtime, the clock or an output line failed, or the run did not finish
};

const char* SimOutcomeName(SimOutcome outcome);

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
};

struct SimRunOptions {
  std::vector<TraceSink*> sinks;
  ProgressLine* progress = nullptr;
};

// Runs until the source finishes or stops, a failure ends the run, or the run exceeds its bound
// (the program's ticks + every starve + the longest stop + one second: no fault hangs it).
// Per tick: wait for the clock; apply the faults due; read e-stop and limits (a read failure
// counts as an e-stop); take the source's setpoints; write each live axis's sink; drive the
// trigger output as the source says (never once a stop is requested); record the row; let the
// motors follow for one tick.
SimReport RunSimulation(const SimProgram& program, const std::vector<Fault>& faults,
                        TickSource& source, TickClock& clock, SimRig& rig,
                        const SimRunOptions& options);

}  // namespace glidepath::host
