// The scenario reader: top level, axes and moves, each object with a closed set of keys.
#include "glidepath/host/scenario/scenario.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "glidepath/host/geometry/parse_path.h"
#include "glidepath/host/profiles/parse_profile.h"
#include "glidepath/host/scenario/json_input.h"
#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"

namespace glidepath::host {

using nlohmann::json;

namespace {

// Axis names become CSV columns and JSON keys: keep them to a plain identifier alphabet.
bool IsPlainName(const std::string& name) {
  if (name.empty() || name.size() > 32) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

// "shaper": {"type", "freq_hz", "damping_ratio"}.
ShaperSpec ReadShaper(const json& value, const std::string& file, const std::string& pointer) {
  const JsonFields fields(value, file, pointer, {"type", "freq_hz", "damping_ratio"});
  ShaperSpec shaper;
  const std::string type = fields.String("type");
  const std::optional<ShaperType> known = ShaperTypeFromName(type);
  if (!known) fields.Fail("type", "unknown shaper type \"" + type + "\"; expected one of " + ShaperTypeList());
  shaper.type = *known;
  shaper.freq_hz = fields.PositiveNumber("freq_hz");
  if (const std::optional<double> damping = fields.OptionalNumber("damping_ratio")) {
    if (!(*damping >= 0 && *damping < 1)) fields.Fail("damping_ratio", "must be in [0, 1), got " + MessageNumber(*damping));
    shaper.damping_ratio = *damping;
  }
  // A bound on what a shaper adds to the program, so that its ticks stay countable.
  const double lasts_s = MakeShaper(shaper).duration_s();
  if (lasts_s > kMaxShaperDurationS) {
    fields.Fail("freq_hz", "the shaper would last " + MessageNumber(lasts_s) + " s; at most " +
                               MessageNumber(kMaxShaperDurationS) + " s");
  }
  return shaper;
}

AxisSpec ReadAxis(const json& value, const std::string& file, const std::string& pointer) {
  const JsonFields fields(value, file, pointer,
                          {"name", "unit", "counts_per_unit", "min", "max", "v_max", "a_max", "j_max", "shaper"});
  AxisSpec axis;
  axis.pointer = pointer;
  axis.name = fields.String("name");
  if (!IsPlainName(axis.name)) {
    fields.Fail("name", "axis names are 1 to 32 characters from A-Z, a-z, 0-9, '_', '-', '.'");
  }
  axis.unit = fields.OptionalString("unit").value_or("unit");
  if (axis.unit.empty() || axis.unit.size() > 16) fields.Fail("unit", "must be 1 to 16 characters");
  axis.counts_per_unit = fields.PositiveNumber("counts_per_unit");
  axis.min = fields.OptionalNumber("min");
  axis.max = fields.OptionalNumber("max");
  if (axis.min && axis.max && !(*axis.min < *axis.max)) fields.Fail("max", "must be greater than min");
  axis.v_max = fields.OptionalPositiveNumber("v_max");
  axis.a_max = fields.OptionalPositiveNumber("a_max");
  axis.j_max = fields.OptionalPositiveNumber("j_max");
  if (fields.Has("shaper")) axis.shaper = ReadShaper(fields.Get("shaper"), file, fields.PointerOf("shaper"));
  return axis;
}

MoveSpec ReadMove(const json& value, const std::string& file, const std::string& pointer, int axes,
                  uint32_t tick_hz) {
  const JsonFields fields(value, file, pointer, {"path", "profile", "keyframes", "dwell_s", "trigger_pulse_s", "blend"});
  MoveSpec move;
  move.pointer = pointer;
  if (fields.Has("keyframes")) {
    if (fields.Has("profile")) fields.Fail("profile", "a move with keyframes has no profile: the keyframes time it");
    KeyframedMove keyframed = ParseKeyframes(fields.Get("keyframes"), fields.Has("path") ? &fields.Get("path") : nullptr,
                                             file, pointer, axes, tick_hz);
    move.path = std::move(keyframed.path);
    move.profile = std::move(keyframed.profile);
    move.keyframes = std::move(keyframed.frames);
  } else {
    move.path = ParsePath(fields.Get("path"), file, fields.PointerOf("path"), axes);
    move.profile = ParseProfile(fields.Get("profile"), file, fields.PointerOf("profile"));
  }
  if (move.path->piece_count() > kMaxMovePieces) {  // the same limit for plan, sim, length, compare
    fields.Fail(fields.Has("keyframes") ? "keyframes" : "path", "has " + std::to_string(move.path->piece_count()) +
                                                                    " pieces; a move holds at most " + std::to_string(kMaxMovePieces));
  }
  move.dwell_s = fields.OptionalNonNegativeNumber("dwell_s").value_or(0.0);
  move.trigger_pulse_s = fields.OptionalNonNegativeNumber("trigger_pulse_s");
  move.blend = fields.OptionalPositiveNumber("blend");
  return move;
}

std::string FormatPoint(const Point& p, int axes) {
  std::string out = "(";
  for (int i = 0; i < axes; ++i) {
    out += std::string(i ? ", " : "") + MessageNumber(p[i]);
  }
  return out + ")";
}

// A move starts where the one before it ends: the core's stream has no jumps.
void CheckJoin(const Scenario& scenario, std::size_t i) {
  const int axes = static_cast<int>(scenario.axes.size());
  const Point end = scenario.moves[i - 1].path->End();
  const Point start = scenario.moves[i].path->Start();
  for (int a = 0; a < axes; ++a) {
    const double scale = std::max({1.0, std::fabs(end[a]), std::fabs(start[a])});
    if (std::fabs(end[a] - start[a]) > 1e-9 * scale) {
      throw InputError(scenario.file, JsonPointerAppend(scenario.moves[i].pointer, "path"),
                       "the path starts at " + FormatPoint(start, axes) + " but move " + std::to_string(i - 1) +
                           " ends at " + FormatPoint(end, axes));
    }
  }
}

// An optimal move runs as fast as every axis allows: each axis must say how fast that is.
void CheckOptimalLimits(const Scenario& scenario, std::size_t i) {
  for (const AxisSpec& axis : scenario.axes) {
    for (const char* key : {"v_max", "a_max"}) {
      const bool has = key[0] == 'v' ? axis.v_max.has_value() : axis.a_max.has_value();
      if (has) continue;
      throw InputError(scenario.file, axis.pointer,
                       "axis \"" + axis.name + "\" has no " + key + ", which the \"optimal\" profile of move " +
                           std::to_string(i) + " needs on every axis");
    }
  }
}

// A trigger pulse fires once the shaped motion is at rest: T_n of the slowest-settling shaper
// after the move's end, and it must end within the dwell.
void CheckTriggerSettles(const Scenario& scenario, std::size_t i) {
  const MoveSpec& move = scenario.moves[i];
  if (!move.trigger_pulse_s) return;
  const AxisSpec* slowest = nullptr;
  double settle_s = 0;
  for (const AxisSpec& axis : scenario.axes) {
    if (!axis.shaper) continue;
    const double lasts_s = MakeShaper(*axis.shaper).duration_s();
    if (lasts_s > settle_s) {
      settle_s = lasts_s;
      slowest = &axis;
    }
  }
  if (slowest == nullptr || move.dwell_s >= settle_s + *move.trigger_pulse_s) return;
  throw InputError(scenario.file, JsonPointerAppend(move.pointer, "dwell_s"),
                   "move " + std::to_string(i) + "'s dwell of " + MessageNumber(move.dwell_s) +
                       " s cannot hold its trigger pulse at rest: axis \"" + slowest->name + "\"'s " +
                       ShaperTypeName(slowest->shaper->type) + " shaper settles " + MessageNumber(settle_s) +
                       " s after the move, so the dwell needs at least " + MessageNumber(settle_s + *move.trigger_pulse_s) +
                       " s (that and the pulse of " + MessageNumber(*move.trigger_pulse_s) + " s)");
}

}  // namespace

uint32_t CheckTickHz(double hz, const std::string& file, const std::string& pointer) {
  if (!std::isfinite(hz) || hz != std::floor(hz)) throw InputError(file, pointer, "must be a whole number of Hz");
  if (hz < kMinTickHz || hz > kMaxTickHz) {
    throw InputError(file, pointer, "must be between " + std::to_string(kMinTickHz) + " and " +
                                        std::to_string(kMaxTickHz) + " Hz");
  }
  return static_cast<uint32_t>(hz);
}

namespace {

// Everything of a scenario but its moves, from fields that allow those keys.
Scenario ReadHead(const JsonFields& fields, const std::string& file, std::optional<uint32_t> tick_hz) {
  Scenario scenario;
  scenario.file = file;
  scenario.description = fields.OptionalString("description");
  scenario.tick_hz = CheckTickHz(fields.Number("tick_hz"), file, "/tick_hz");
  if (tick_hz) scenario.tick_hz = *tick_hz;
  scenario.tolerance_counts = fields.OptionalPositiveNumber("tolerance_counts").value_or(0.25);
  if (scenario.tolerance_counts > 1e6) fields.Fail("tolerance_counts", "must be at most 1e6 counts");
  // Below this the planner's tables (u to 2^-30 of a piece) could not meet it on a long piece, and
  // the failure would be reported at a move's path instead of here.
  if (scenario.tolerance_counts < 1e-3) {
    fields.Fail("tolerance_counts",
                "must be at least 0.001 counts (is " + MessageNumber(scenario.tolerance_counts) + ")");
  }

  const json& axes = fields.Array("axes");
  if (axes.empty() || axes.size() > kMaxScenarioAxes) {
    fields.Fail("axes", "must list 1 to " + std::to_string(kMaxScenarioAxes) + " axes");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const std::string pointer = JsonPointerAppend("/axes", i);
    scenario.axes.push_back(ReadAxis(axes[i], file, pointer));
    if (!names.insert(scenario.axes.back().name).second) {
      throw InputError(file, JsonPointerAppend(pointer, "name"), "duplicate axis name \"" + scenario.axes.back().name + "\"");
    }
  }
  if (fields.Has("faults")) {
    if (!fields.Get("faults").is_array()) fields.Fail("faults", "expected an array");
    scenario.faults = fields.Get("faults");
  }
  if (fields.Has("sim")) {
    if (!fields.Get("sim").is_object()) fields.Fail("sim", "expected an object");
    scenario.sim = fields.Get("sim");
  }
  return scenario;
}

}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& file, std::optional<uint32_t> tick_hz) {
  const json root = ParseJsonText(text, file);
  const JsonFields fields(root, file, "",
                          {"description", "tick_hz", "tolerance_counts", "axes", "moves", "faults", "sim"});
  Scenario scenario = ReadHead(fields, file, tick_hz);
  const json& moves = fields.Array("moves");
  if (moves.empty()) fields.Fail("moves", "must list at least one move");
  const int axis_count = static_cast<int>(scenario.axes.size());
  for (std::size_t i = 0; i < moves.size(); ++i) {
    scenario.moves.push_back(ReadMove(moves[i], file, JsonPointerAppend("/moves", i), axis_count, scenario.tick_hz));
    if (i > 0) CheckJoin(scenario, i);
    if (scenario.moves.back().profile.optimal) CheckOptimalLimits(scenario, i);
    CheckTriggerSettles(scenario, i);
  }
  return scenario;
}

Scenario ParseMachineScenario(const std::string& text, const std::string& file, std::optional<uint32_t> tick_hz,
                              std::optional<nlohmann::json>* gcode) {
  const json root = ParseJsonText(text, file);
  const JsonFields fields(root, file, "",
                          {"description", "tick_hz", "tolerance_counts", "axes", "gcode", "faults", "sim"});
  Scenario scenario = ReadHead(fields, file, tick_hz);
  if (fields.Has("gcode")) *gcode = fields.Get("gcode");
  return scenario;
}

MoveSpec ParseMove(const nlohmann::json& value, const std::string& file, const std::string& pointer,
                   int axis_count, uint32_t tick_hz) {
  return ReadMove(value, file, pointer, axis_count, tick_hz);
}

void AppendMove(Scenario& scenario, MoveSpec move) {
  scenario.moves.push_back(std::move(move));
  if (scenario.moves.size() > 1) CheckJoin(scenario, scenario.moves.size() - 1);
  if (scenario.moves.back().profile.optimal) CheckOptimalLimits(scenario, scenario.moves.size() - 1);
  CheckTriggerSettles(scenario, scenario.moves.size() - 1);
}

InputError AtMoveSource(const Scenario& scenario, const InputError& error) {
  if (scenario.move_sources.empty()) return error;
  return AtMoveSource(scenario.file, [&scenario](std::size_t index) -> const SourcePosition* {
    return index < scenario.move_sources.size() ? &scenario.move_sources[index] : nullptr;
  }, error);
}

InputError AtMoveSource(const std::string& file,
                        const std::function<const SourcePosition*(std::size_t)>& source_of,
                        const InputError& error) {
  static const std::string kMoves = "/moves/";
  const std::string& pointer = error.pointer();
  if (error.file() != file || pointer.compare(0, kMoves.size(), kMoves) != 0) return error;
  std::size_t index = 0, at = kMoves.size();
  for (; at < pointer.size() && std::isdigit(static_cast<unsigned char>(pointer[at])); ++at) {
    index = index * 10 + static_cast<std::size_t>(pointer[at] - '0');
    if (index > (std::size_t{1} << 40)) return error;
  }
  if (at == kMoves.size() || (at < pointer.size() && pointer[at] != '/')) return error;
  const SourcePosition* source = source_of(index);
  if (source == nullptr) return error;
  // What of the move was wrong (its dwell_s, its profile), as the scenario would have named it.
  const std::string what = at < pointer.size() ? pointer.substr(at + 1) + ": " : "";
  return InputError(file + ":" + std::to_string(source->line) + ":" + std::to_string(source->column), "",
                    what + error.message());
}

Scenario ReadScenarioFile(const std::string& file, std::optional<uint32_t> tick_hz) {
  return ParseScenario(ReadTextFile(file), file, tick_hz);
}

}  // namespace glidepath::host
