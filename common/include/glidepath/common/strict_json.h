// ParseJsonText: JSON text to a value, strictly: a duplicate key, deep nesting or a syntax error
// is an InputError naming where it is. Every reader of outside JSON (scenarios, driver maps)
// uses it.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace glidepath {

// The deepest nesting of arrays and objects ParseJsonText accepts (a scenario needs about 6).
inline constexpr std::size_t kMaxJsonDepth = 64;
// The longest array ParseJsonText accepts: the points of a path of 8192 Bezier pieces (3n + 1;
// nothing else in a scenario or map is longer). Refused as it is parsed, so that a list of a
// million points costs no more memory than one of this length.
inline constexpr std::size_t kMaxJsonArrayElements = 3 * 8192 + 1;
// The most values (numbers, strings, arrays, objects ...) in one text: about 200 000 moves of
// an eight-axis polyline; it bounds the parsed tree's memory (a few hundred MB at worst) however
// the 64 MiB of text are spent.
inline constexpr std::size_t kMaxJsonValues = std::size_t{1} << 22;

// Parses JSON text. Throws InputError naming a NUL byte's line and column; at the pointer of the
// first array longer than kMaxJsonArrayElements and of the value past kMaxJsonValues; at the
// pointer of a key that appears twice in one object (nlohmann would silently keep the last), of
// the first array or object nested deeper than kMaxJsonDepth, and, for a syntax error, of the
// innermost array or object the parser was in ("" at the top), saying the line and column; a
// number too large for a double is a syntax error too ("" and the number).
nlohmann::json ParseJsonText(const std::string& text, const std::string& file);

}  // namespace glidepath
