// Strict JSON input: parsing with duplicate-key detection, JSON pointers, closed-key objects.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace glidepath::host {

// A text input (a scenario): ReadInputFile with the text limit, "-" for standard input.
// Throws InputError(file, "", ...) when it cannot be read or is not a regular file.
std::string ReadTextFile(const std::string& file);

// The deepest nesting of arrays and objects ParseJsonText accepts (a scenario needs about 6).
inline constexpr std::size_t kMaxJsonDepth = 64;

// The most pieces one move's path may have, for every command (the host runtime's capacity).
inline constexpr std::size_t kMaxMovePieces = 8192;
// The longest array ParseJsonText accepts: a path of kMaxMovePieces Bezier pieces has 3n + 1
// points, and nothing else in a scenario is longer. Refused as it is parsed, so that a list of
// a million points costs no more memory than one of this length.
inline constexpr std::size_t kMaxJsonArrayElements = 3 * kMaxMovePieces + 1;
// The most values (numbers, strings, arrays, objects ...) in one text: about 200 000 moves of
// an eight-axis polyline; it bounds the parsed tree's memory (a few hundred MB at worst) however
// the 64 MiB of text are spent.
inline constexpr std::size_t kMaxJsonValues = std::size_t{1} << 22;

// Parses JSON text. Throws InputError naming a NUL byte's line and column, the line and column of a syntax error, the pointer
// of a key that appears twice in one object (nlohmann would silently keep the last), and the
// pointer of the first array or object nested deeper than kMaxJsonDepth, of an array longer than
// kMaxJsonArrayElements, and of the value past kMaxJsonValues; a number too large for a double
// is a syntax error too.
nlohmann::json ParseJsonText(const std::string& text, const std::string& file);

// RFC 6901 pointers: the pointer of a member or element under `pointer`.
std::string PointerAppend(const std::string& pointer, const std::string& key);
std::string PointerAppend(const std::string& pointer, std::size_t index);

// Reads one JSON object whose keys form a closed set: constructing it throws InputError for a
// value that is not an object and for the first key not in `allowed`. The getters throw
// InputError with the member's pointer for a missing, mistyped or out-of-domain value.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string file, std::string pointer,
             std::initializer_list<const char*> allowed);

  bool Has(const char* key) const;
  const nlohmann::json& Get(const char* key) const;  // required, any type
  std::string PointerOf(const char* key) const { return PointerAppend(pointer_, key); }
  const std::string& pointer() const { return pointer_; }
  const std::string& file() const { return file_; }

  // A finite number.
  double Number(const char* key) const;
  std::optional<double> OptionalNumber(const char* key) const;
  // A finite number > 0 (or >= 0 for NonNegative).
  double PositiveNumber(const char* key) const;
  std::optional<double> OptionalPositiveNumber(const char* key) const;
  std::optional<double> OptionalNonNegativeNumber(const char* key) const;
  std::string String(const char* key) const;
  std::optional<std::string> OptionalString(const char* key) const;
  std::optional<bool> OptionalBool(const char* key) const;
  const nlohmann::json& Array(const char* key) const;  // a JSON array, possibly empty

  [[noreturn]] void Fail(const char* key, const std::string& message) const;

 private:
  const nlohmann::json& object_;
  std::string file_;
  std::string pointer_;
};

// A finite number at `pointer`, or InputError.
double NumberAt(const nlohmann::json& value, const std::string& file, const std::string& pointer);

}  // namespace glidepath::host
