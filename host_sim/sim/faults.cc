// Faults: one object per fault, each key checked against its type.
#include "glidepath/host/sim/faults.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "glidepath/host/sim/json_fields.h"
#include "glidepath/host/support/input_error.h"

namespace glidepath::host {

const char* FaultTypeName(FaultType type) {
  switch (type) {
    case FaultType::kEstop: return "estop";
    case FaultType::kLimit: return "limit";
    case FaultType::kDriveTimeout: return "drive_timeout";
    case FaultType::kDriveError: return "drive_error";
    case FaultType::kStarve: return "starve";
  }
  return "unknown";
}

namespace {

bool NeedsAxis(FaultType type) {
  return type == FaultType::kLimit || type == FaultType::kDriveTimeout ||
         type == FaultType::kDriveError;
}

FaultType ParseType(const nlohmann::json& value, const std::string& file, const std::string& pointer) {
  const std::string name = json_fields::String(value, file, pointer);
  for (FaultType type : {FaultType::kEstop, FaultType::kLimit, FaultType::kDriveTimeout,
                         FaultType::kDriveError, FaultType::kStarve}) {
    if (name == FaultTypeName(type)) return type;
  }
  throw InputError(file, pointer,
                   "unknown fault type \"" + name +
                       "\" (expected estop, limit, drive_timeout, drive_error or starve)");
}

Fault ParseOne(const nlohmann::json& entry, const std::string& file, const std::string& pointer,
               const SimProgram& program, const PlantConfig& plants) {
  if (!entry.is_object()) throw InputError(file, pointer, "expected an object");
  if (!entry.contains("type")) throw InputError(file, pointer, "missing \"type\"");
  Fault fault;
  fault.type = ParseType(entry["type"], file, pointer + "/type");
  switch (fault.type) {
    case FaultType::kEstop: json_fields::RequireObject(entry, file, pointer, {"at_s", "type"}); break;
    case FaultType::kLimit:
    case FaultType::kDriveTimeout:
      json_fields::RequireObject(entry, file, pointer, {"at_s", "type", "axis"});
      break;
    case FaultType::kDriveError:
      json_fields::RequireObject(entry, file, pointer, {"at_s", "type", "axis", "message"});
      break;
    case FaultType::kStarve:
      json_fields::RequireObject(entry, file, pointer, {"at_s", "type", "duration_s"});
      break;
  }

  if (!entry.contains("at_s")) throw InputError(file, pointer, "missing \"at_s\"");
  fault.at_s = json_fields::Positive(entry["at_s"], file, pointer + "/at_s", /*zero_ok=*/true);
  if (fault.at_s > program.duration_s()) {
    char why[160];
    std::snprintf(why, sizeof why, "%g s is after the program's end (%g s)", fault.at_s,
                  program.duration_s());
    throw InputError(file, pointer + "/at_s", why);
  }
  fault.at_tick = static_cast<uint64_t>(std::llround(fault.at_s * program.tick_hz));

  if (NeedsAxis(fault.type)) {
    if (!entry.contains("axis")) throw InputError(file, pointer, "missing \"axis\"");
    const std::string name = json_fields::String(entry["axis"], file, pointer + "/axis");
    fault.axis = program.AxisIndex(name);
    if (fault.axis < 0) throw InputError(file, pointer + "/axis", "no axis is named \"" + name + "\"");
    if (fault.type != FaultType::kLimit && plants.axes[fault.axis].stepper) {
      throw InputError(file, pointer + "/axis",
                       "axis \"" + name + "\" is a stepper axis; drive faults apply to servo drives");
    }
  }
  if (fault.type == FaultType::kDriveError) {
    fault.message = entry.contains("message")
                        ? json_fields::String(entry["message"], file, pointer + "/message")
                        : "alarm";
  }
  if (fault.type == FaultType::kStarve) {
    if (!entry.contains("duration_s")) throw InputError(file, pointer, "missing \"duration_s\"");
    fault.duration_s = json_fields::Positive(entry["duration_s"], file, pointer + "/duration_s");
    fault.duration_ticks =
        std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(fault.duration_s * program.tick_hz)));
  }
  if (fault.type != FaultType::kStarve) {
    for (const SimAxis& axis : program.axes) {
      if (!axis.a_max) {
        throw InputError(file, pointer + "/type",
                         "a controlled stop needs a_max on every axis, and axis \"" + axis.name +
                             "\" has none");
      }
    }
  }
  return fault;
}

}  // namespace

std::vector<Fault> ParseFaults(const nlohmann::json* faults, const std::string& file,
                               const SimProgram& program, const PlantConfig& plants) {
  std::vector<Fault> out;
  if (faults == nullptr) return out;
  if (!faults->is_array()) throw InputError(file, "/faults", "expected an array of faults");
  for (size_t i = 0; i < faults->size(); ++i) {
    out.push_back(ParseOne((*faults)[i], file, "/faults/" + std::to_string(i), program, plants));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Fault& a, const Fault& b) { return a.at_tick < b.at_tick; });
  return out;
}

}  // namespace glidepath::host
