// Faults: one object per fault, each key checked against its type.
#include "glidepath/host/sim/faults.h"

#include <algorithm>
#include <cmath>

#include "glidepath/host/scenario/json_input.h"
#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"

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
  if (value.is_string()) {
    const std::string name = value.get<std::string>();
    for (FaultType type : {FaultType::kEstop, FaultType::kLimit, FaultType::kDriveTimeout,
                           FaultType::kDriveError, FaultType::kStarve}) {
      if (name == FaultTypeName(type)) return type;
    }
  }
  throw InputError(file, pointer,
                   "expected a fault type: \"estop\", \"limit\", \"drive_timeout\", \"drive_error\" or "
                   "\"starve\"");
}

std::initializer_list<const char*> AllowedKeys(FaultType type) {
  static const std::initializer_list<const char*> kEstop = {"at_s", "type"};
  static const std::initializer_list<const char*> kAxis = {"at_s", "type", "axis"};
  static const std::initializer_list<const char*> kLimit = {"at_s", "type", "axis", "end"};
  static const std::initializer_list<const char*> kDriveError = {"at_s", "type", "axis", "message"};
  static const std::initializer_list<const char*> kStarve = {"at_s", "type", "duration_s"};
  switch (type) {
    case FaultType::kEstop: return kEstop;
    case FaultType::kLimit: return kLimit;
    case FaultType::kDriveTimeout: return kAxis;
    case FaultType::kDriveError: return kDriveError;
    case FaultType::kStarve: return kStarve;
  }
  return kEstop;
}

Fault ParseOne(const nlohmann::json& entry, const std::string& file, const std::string& pointer,
               const SimProgram& program, const PlantConfig& plants) {
  if (!entry.is_object()) throw InputError(file, pointer, "expected an object");
  if (!entry.contains("type")) throw InputError(file, pointer, "missing required key \"type\"");
  Fault fault;
  fault.type = ParseType(entry["type"], file, JsonPointerAppend(pointer, "type"));
  const JsonFields fields(entry, file, pointer, AllowedKeys(fault.type));

  fault.at_s = fields.Number("at_s");
  if (fault.at_s < 0) fields.Fail("at_s", "must not be negative");
  if (fault.at_s > program.duration_s()) {
    fields.Fail("at_s", MessageNumber(fault.at_s) + " s is after the program's end (" +
                            MessageNumber(program.duration_s()) + " s)");
  }
  fault.at_tick = static_cast<uint64_t>(std::llround(fault.at_s * program.tick_hz));

  if (NeedsAxis(fault.type)) {
    const std::string name = fields.String("axis");
    fault.axis = program.AxisIndex(name);
    if (fault.axis < 0) fields.Fail("axis", "no axis is named \"" + name + "\"");
    if (fault.type != FaultType::kLimit && plants.axes[fault.axis].stepper) {
      fields.Fail("axis", "axis \"" + name + "\" is a stepper axis; drive faults apply to servo drives");
    }
  }
  if (fault.type == FaultType::kLimit) {
    const std::optional<std::string> end = fields.OptionalString("end");
    if (end && *end != "min" && *end != "max") fields.Fail("end", "expected \"min\" or \"max\"");
    if (end) fault.end = *end == "min" ? FaultEnd::kMin : FaultEnd::kMax;
  }
  if (fault.type == FaultType::kDriveError) fault.message = fields.OptionalString("message").value_or("alarm");
  if (fault.type == FaultType::kStarve) {
    fault.duration_s = fields.PositiveNumber("duration_s");
    fault.duration_ticks =
        std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(fault.duration_s * program.tick_hz)));
  }
  if (fault.type != FaultType::kStarve) {
    for (const SimAxis& axis : program.axes) {
      if (!axis.a_max) {
        fields.Fail("type", "a controlled stop needs a_max on every axis, and axis \"" + axis.name +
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
    out.push_back(ParseOne((*faults)[i], file, JsonPointerAppend("/faults", i), program, plants));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Fault& a, const Fault& b) { return a.at_tick < b.at_tick; });
  return out;
}

}  // namespace glidepath::host
