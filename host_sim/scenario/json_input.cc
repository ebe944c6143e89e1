// Strict JSON input: file reading and closed-key objects (the strict parser is ParseJsonText).
#include "glidepath/host/scenario/json_input.h"

#include <cmath>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/common/input_file.h"

namespace glidepath::host {

using nlohmann::json;

std::string ReadTextFile(const std::string& file) {
  InputFileRules rules;
  rules.stdin_dash = true;
  return ReadInputFile(file, rules);
}

double NumberAt(const json& value, const std::string& file, const std::string& pointer) {
  if (!value.is_number()) throw InputError(file, pointer, "expected a number");
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(file, pointer, "expected a finite number");
  return number;
}

JsonFields::JsonFields(const json& object, std::string file, std::string pointer,
                       std::initializer_list<const char*> allowed)
    : object_(object), file_(std::move(file)), pointer_(std::move(pointer)) {
  if (!object_.is_object()) throw InputError(file_, pointer_, "expected an object");
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    bool known = false;
    for (const char* key : allowed) known = known || it.key() == key;
    if (!known) {
      std::string expected;
      for (const char* key : allowed) expected += std::string(expected.empty() ? "" : ", ") + key;
      throw InputError(file_, JsonPointerAppend(pointer_, it.key()),
                       "unknown key \"" + it.key() + "\" (expected one of: " + expected + ")");
    }
  }
}

bool JsonFields::Has(const char* key) const { return object_.contains(key); }

const json& JsonFields::Get(const char* key) const {
  if (!Has(key)) throw InputError(file_, pointer_, std::string("missing required key \"") + key + "\"");
  return object_.at(key);
}

void JsonFields::Fail(const char* key, const std::string& message) const {
  throw InputError(file_, PointerOf(key), message);
}

double JsonFields::Number(const char* key) const { return NumberAt(Get(key), file_, PointerOf(key)); }

std::optional<double> JsonFields::OptionalNumber(const char* key) const {
  if (!Has(key)) return std::nullopt;
  return Number(key);
}

double JsonFields::PositiveNumber(const char* key) const {
  const double value = Number(key);
  if (!(value > 0)) Fail(key, "must be greater than 0");
  return value;
}

std::optional<double> JsonFields::OptionalPositiveNumber(const char* key) const {
  if (!Has(key)) return std::nullopt;
  return PositiveNumber(key);
}

std::optional<double> JsonFields::OptionalNonNegativeNumber(const char* key) const {
  if (!Has(key)) return std::nullopt;
  const double value = Number(key);
  if (value < 0) Fail(key, "must not be negative");
  return value;
}

std::string JsonFields::String(const char* key) const {
  const json& value = Get(key);
  if (!value.is_string()) Fail(key, "expected a string");
  return value.get<std::string>();
}

std::optional<std::string> JsonFields::OptionalString(const char* key) const {
  if (!Has(key)) return std::nullopt;
  return String(key);
}

std::optional<bool> JsonFields::OptionalBool(const char* key) const {
  if (!Has(key)) return std::nullopt;
  const json& value = Get(key);
  if (!value.is_boolean()) Fail(key, "expected true or false");
  return value.get<bool>();
}

const json& JsonFields::Array(const char* key) const {
  const json& value = Get(key);
  if (!value.is_array()) Fail(key, "expected an array");
  return value;
}

}  // namespace glidepath::host
