// json_fields: object, number and string checks with JSON pointers in the errors.
#include "glidepath/host/sim/json_fields.h"

#include <cmath>

#include "glidepath/host/support/input_error.h"

namespace glidepath::host::json_fields {

std::string Token(const std::string& key) {
  std::string out;
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

void RequireObject(const nlohmann::json& value, const std::string& file, const std::string& pointer,
                   std::initializer_list<const char*> allowed) {
  if (!value.is_object()) throw InputError(file, pointer, "expected an object");
  for (const auto& item : value.items()) {
    bool known = false;
    for (const char* key : allowed) known = known || item.key() == key;
    if (!known) {
      std::string list;
      for (const char* key : allowed) list += std::string(list.empty() ? "" : ", ") + key;
      throw InputError(file, pointer + "/" + Token(item.key()),
                       "unknown key \"" + item.key() + "\" (expected one of: " + list + ")");
    }
  }
}

double Number(const nlohmann::json& value, const std::string& file, const std::string& pointer) {
  if (!value.is_number()) throw InputError(file, pointer, "expected a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw InputError(file, pointer, "expected a finite number");
  return x;
}

double Positive(const nlohmann::json& value, const std::string& file, const std::string& pointer,
                bool zero_ok) {
  const double x = Number(value, file, pointer);
  if (zero_ok ? x < 0 : x <= 0) {
    throw InputError(file, pointer, zero_ok ? "must be zero or more" : "must be greater than zero");
  }
  return x;
}

std::string String(const nlohmann::json& value, const std::string& file, const std::string& pointer) {
  if (!value.is_string()) throw InputError(file, pointer, "expected a string");
  return value.get<std::string>();
}

}  // namespace glidepath::host::json_fields
