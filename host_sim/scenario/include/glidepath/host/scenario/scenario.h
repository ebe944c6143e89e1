// Scenario: the JSON file a user writes (axes, moves, timing), read strictly into plain structs.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/host/geometry/path.h"
#include "glidepath/host/keyframes/keyframes.h"
#include "glidepath/host/profiles/profile_spec.h"
#include "glidepath/host/shaping/shaper.h"

namespace glidepath::host {

// One axis: how user units map to counts, and the optional limits the plan checks.
struct AxisSpec {
  std::string name;            // unique; a column of setpoints.csv
  std::string unit;            // for messages and outputs ("mm", "deg")
  double counts_per_unit = 1;  // > 0
  std::optional<double> min, max;      // position range in units
  std::optional<double> v_max, a_max;  // > 0, units/s and units/s^2
  std::optional<double> j_max;         // > 0, units/s^3: "optimal" moves keep the axis's jerk within it
  std::optional<ShaperSpec> shaper;    // "shaper": the input shaper of the axis's reference
  std::string pointer;                 // "/axes/N", for messages
};

// One move: a path, a speed profile along it, then an optional dwell and camera trigger.
struct MoveSpec {
  std::optional<Path> path;  // from ParsePath (geometry stage); always set after parsing
  ProfileSpec profile;       // from ParseProfile (profile stage), "fit" included
  std::vector<Keyframe> keyframes;  // a keyframed move's (path and profile made from them); else empty
  double dwell_s = 0;      // >= 0
  std::optional<double> trigger_pulse_s;  // >= 0: a pulse at the start of the dwell
  std::optional<double> blend;            // > 0, units: round the path's corners within this (BlendCorners)
  std::string pointer;                    // "/moves/N"
};

// Where a move came from in a G-code program: its block's line and column (1-based).
struct SourcePosition {
  int line = 0;
  int column = 0;
};

struct Scenario {
  std::string file;  // as given; every InputError names it
  std::optional<std::string> description;
  uint32_t tick_hz = 1000;
  double tolerance_counts = 0.25;  // certified bound is 0.5 + this, in counts
  std::vector<AxisSpec> axes;
  std::vector<MoveSpec> moves;
  // Read by the simulator (host_sim/sim), kept raw here: only their kind is checked.
  std::optional<nlohmann::json> faults;  // an array
  std::optional<nlohmann::json> sim;     // an object
  // Read from G-code: each move's block (AtMoveSource); empty for a scenario file.
  std::vector<SourcePosition> move_sources;
};

// The most axes a scenario may have: the core's compile-time default.
inline constexpr std::size_t kMaxScenarioAxes = 8;
// The tick rates a scenario may ask for, in Hz.
inline constexpr uint32_t kMinTickHz = 1;
inline constexpr uint32_t kMaxTickHz = 1000000;

// Parses a scenario. Throws InputError(file, pointer, message) for anything wrong: syntax,
// unknown keys, missing or mistyped values, values outside their domain, a path or profile that
// ParsePath or ParseProfile refuses, and a move that does not start where the one before it
// ends (within 1e-9 of the coordinates' magnitude). A move may give "keyframes" (and "path" as
// "catmull-rom" or "linear") instead of "path" and "profile": ParseKeyframes, timed at the
// scenario's tick_hz or at `tick_hz` when given, which then becomes the scenario's (the CLI's
// --tick-hz: keyframes fall on ticks of the rate that runs them).
Scenario ParseScenario(const std::string& text, const std::string& file,
                       std::optional<uint32_t> tick_hz = std::nullopt);
// A machine file for G-code: a scenario without "moves" (refused as an unknown key), with one
// more optional top-level object, "gcode", returned raw in *gcode for the G-code stage to read.
Scenario ParseMachineScenario(const std::string& text, const std::string& file, std::optional<uint32_t> tick_hz,
                              std::optional<nlohmann::json>* gcode);
// One object of a scenario's "moves", read as ParseScenario reads it (pointer "/moves/N").
MoveSpec ParseMove(const nlohmann::json& value, const std::string& file, const std::string& pointer,
                   int axis_count, uint32_t tick_hz);
// Appends a move, checked as ParseScenario checks each move: it must start where the last one
// ends (InputError at its path), an optimal profile needs the axes' limits, and a trigger pulse
// must fit its dwell once the axes' shapers have settled (InputError at its dwell_s).
void AppendMove(Scenario& scenario, MoveSpec move);
// An error at "/moves/N..." of a scenario read from G-code, named instead by the block that made
// move N: InputError("FILE:LINE:COLUMN", "", "KEY: message") (KEY the rest of the pointer, e.g.
// dwell_s, when there is one), as the G-code reader's own errors are.
// Any other error is returned as it is.
InputError AtMoveSource(const Scenario& scenario, const InputError& error);
// The same with move N's block from source_of(N) (nullptr: not known, the error as it is).
InputError AtMoveSource(const std::string& file,
                        const std::function<const SourcePosition*(std::size_t)>& source_of,
                        const InputError& error);
// Reads and parses the file.
Scenario ReadScenarioFile(const std::string& file, std::optional<uint32_t> tick_hz = std::nullopt);

// Checks an override of the tick rate (the CLI's --tick-hz). Throws InputError naming `origin`.
uint32_t CheckTickHz(double hz, const std::string& file, const std::string& pointer);

}  // namespace glidepath::host
