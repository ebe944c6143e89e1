// json_fields: the small checks that the sim's readers of the scenario's raw JSON share.
#pragma once

#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace glidepath::host::json_fields {

// A JSON pointer token for `key` (RFC 6901: "~" as "~0", "/" as "~1").
std::string Token(const std::string& key);

// Throws InputError(file, pointer, ...) unless `value` is an object whose keys are all in `allowed`.
void RequireObject(const nlohmann::json& value, const std::string& file, const std::string& pointer,
                   std::initializer_list<const char*> allowed);

// The finite number at `value` (pointer names it), or InputError.
double Number(const nlohmann::json& value, const std::string& file, const std::string& pointer);

// The number, which must be > 0 (or >= 0 when `zero_ok`), or InputError.
double Positive(const nlohmann::json& value, const std::string& file, const std::string& pointer,
                bool zero_ok = false);

// The string at `value`, or InputError.
std::string String(const nlohmann::json& value, const std::string& file, const std::string& pointer);

}  // namespace glidepath::host::json_fields
