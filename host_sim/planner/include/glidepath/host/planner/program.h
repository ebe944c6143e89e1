// Program: a scenario planned for the core, move by move, with everything the outputs report.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/host/arclength/arc_length_table.h"
#include "glidepath/host/arclength/compact_table.h"
#include "glidepath/host/geometry/path.h"
#include "glidepath/host/profiles/encode_profile.h"
#include "glidepath/host/profiles/profile.h"
#include "glidepath/host/profiles/time_optimal.h"
#include "glidepath/host/reference/reference_move.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/shaping/shaped_reference.h"
#include "glidepath/plan/plan_format.h"
#include "glidepath/profile/profile_desc.h"

namespace glidepath::host {

// What the time-optimal planner found for an "optimal" move.
struct OptimalFigures {
  double grid_duration_s = 0;  // the optimum on the finest grid (before merging into pieces)
  double grid_change = 0;      // the last refinement's relative change of duration
  std::size_t grid_intervals = 0;
  bool closed_form = false;    // a straight line: the trapezoid of the binding limits
  std::vector<SpeedCurvePoint> curve;  // path speed and the maximum-velocity curve against s
};

// One move after planning: its geometry and profile (the reference), the core's records, the
// segment runs the certifier settled on, and the figures.
struct PlannedMove {
  std::size_t index = 0;       // the scenario's move (the first of a flowing run)
  std::size_t last_index = 0;  // the last scenario move planned into this one (consecutive
                               // "optimal" moves without dwell flow as one chain)
  std::string pointer;  // "/moves/N"
  std::unique_ptr<Path> path;
  std::unique_ptr<ArcLengthTable> table;
  std::unique_ptr<Profile> profile;          // s(tau); its own duration is not used
  std::unique_ptr<ReferenceMove> reference;  // over ticks / tick_hz seconds

  ProfileType profile_type = ProfileType::kConstant;
  double requested_duration_s = 0;  // as given, or as computed from the limits
  bool fit = false;
  std::optional<OptimalFigures> optimal;  // set for an "optimal" move
  bool stretched = false;  // "fit" made it longer
  uint32_t ticks = 0;
  uint32_t dwell_ticks = 0;
  uint32_t trigger_ticks = 0;
  uint64_t start_tick = 0;  // the program tick of the move's tick 0
  double duration_s() const;

  CoreCurve curve;
  CompactArcTable compact;
  double table_tolerance_counts = 0;
  EncodedProfile profile_pieces;
  std::vector<PlanRun> runs;
  uint64_t segments = 0;

  std::vector<double> max_velocity;      // per axis, units/s (reference, at ticks)
  std::vector<double> max_acceleration;  // per axis, units/s^2 (reference, velocity steps included)
  std::vector<double> max_jerk;          // per axis, units/s^3 (reference, tick to tick)
  double max_deviation_counts = 0;       // certified, rounded setpoints
  double max_unrounded_deviation_counts = 0;
};

// The outcome of certification: the core's stream from the blob against the reference.
struct Certification {
  double bound_counts = 0;  // 0.5 + tolerance_counts
  double max_deviation_counts = 0;
  double max_unrounded_deviation_counts = 0;
  uint64_t worst_tick = 0;
  uint32_t worst_axis = 0;
  uint64_t ticks = 0;
  std::string stream_fnv1a64;
  // The certifier's own CPU time (StreamCertifier::Add, every move's ticks), for the benchmarks; in
  // no output, as it differs from run to run.
  double cpu_s = 0;
};

// The profile's name as the scenario gave it ("optimal" runs as a table).
const char* ProfileName(const PlannedMove& move);

struct Program {
  std::string file;
  uint32_t tick_hz = 0;
  double tolerance_counts = 0;
  std::vector<AxisSpec> axes;
  std::vector<double> counts_per_unit;
  std::vector<PlannedMove> moves;  // every move, unless PlanOptions::keep_moves is false
  std::size_t move_count = 0;      // the moves planned (and in the plan)
  uint64_t last_tick = 0;  // ticks run 0 .. last_tick
  std::vector<uint8_t> blob;  // the plan's bytes, unless PlanOptions::plan_sink took them
  uint64_t plan_bytes = 0;    // the plan's size
  Certification certification;
  std::vector<std::string> notes;  // what the planner did on its own ("fit" stretches)
  // Per axis when any axis has a shaper (empty otherwise): T_n and the peak acceleration unshaped
  // and shaped. The moves are then segments moves (shaped_program.h: PlanShaped).
  std::vector<AxisShapingFigures> shaping;

  double duration_s() const { return static_cast<double>(last_tick) / tick_hz; }
  std::size_t axis_count() const { return axes.size(); }
};

class TickObserver;
class PlanBytesSink;

// How PlanScenario delivers its outcome. By default everything is held in the Program; a caller
// that writes it out as it comes (plan_sink, on_move, keep_moves false) plans in memory that
// does not grow with the program: each move is dropped once it is in the plan, certified and
// reported.
struct PlanOptions {
  std::optional<uint32_t> tick_hz;  // overrides the scenario's (the CLI's --tick-hz)
  // Sees every tick of the certification run (setpoints.csv rides on it), which runs move by
  // move as the moves are planned. If planning fails after it has seen ticks, the caller
  // discards what it wrote.
  TickObserver* observer = nullptr;
  // Takes the plan's bytes as they are made (PlanWriter); Program::blob then stays empty.
  PlanBytesSink* plan_sink = nullptr;
  // Sees each move once it is planned and certified, in order (its figures are final).
  std::function<void(const Program&, const PlannedMove&)> on_move;
  // Whether Program::moves holds the moves at the end.
  bool keep_moves = true;
};

// Plans a scenario and certifies it: every path and profile parsed and built, the axis limits
// checked (and "fit" moves stretched), the core's records made, segment lengths and table sizes
// refined until the core's stream, run on the host from the encoded blob, stays within
// 0.5 + tolerance_counts of the reference at every tick of every axis. Throws InputError (file,
// pointer, message) for bad input, for limits the program breaks, and for a program that cannot
// be certified.
Program PlanScenario(const Scenario& scenario, const PlanOptions& options = {});

class MoveSource;
// The same for moves pulled from `moves` (move_source.h) as the planner reaches them, `head`
// giving the file, tick rate, tolerance and axes (its own moves are not read): the planner holds
// only the moves of its look-ahead window. Its axes may have no shaper (shaping needs the whole
// program: PlanScenario); throws std::invalid_argument if one has.
Program PlanMoves(const Scenario& head, MoveSource& moves, const PlanOptions& options = {});

// Throws InputError ("cannot certify the plan: at tick T axis "A" is D counts from the
// `reference` (bound B)") when the program's certification is past its bound.
void RequireCertified(const Program& program, const std::string& reference);

}  // namespace glidepath::host
