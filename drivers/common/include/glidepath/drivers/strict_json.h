// ParseJsonText: JSON text to a value, strictly: a duplicate key, deep nesting or a syntax error
// is an InputError naming where it is. Every reader of outside JSON (scenarios, driver maps) uses it.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace glidepath {

// The deepest nesting of arrays and objects ParseJsonText accepts (a scenario needs about 6).
inline constexpr std::size_t kMaxJsonDepth = 64;

// Parses JSON text. Throws InputError at the pointer of a key that appears twice in one object
// (nlohmann would silently keep the last), of the first array or object nested deeper than
// kMaxJsonDepth, and, for a syntax error, of the innermost array or object the parser was in
// ("" at the top), saying the line and column; a number too large for a double is a syntax
// error too ("" and the number).
nlohmann::json ParseJsonText(const std::string& text, const std::string& file);

}  // namespace glidepath
