// Strict JSON input: file reading, closed-key objects, and (from drivers/common) the strict
// parser ParseJsonText and JsonPointerAppend.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "glidepath/common/message_text.h"  // JsonPointerAppend
#include "glidepath/common/strict_json.h"   // ParseJsonText, kMaxJsonDepth

namespace glidepath::host {

// A text input (a scenario): ReadInputFile with the text limit, "-" for standard input.
// Throws InputError(file, "", ...) when it cannot be read or is not a regular file.
std::string ReadTextFile(const std::string& file);

// The most pieces one move's path may have, for every command (the host runtime's capacity).
inline constexpr std::size_t kMaxMovePieces = 8192;
// ParseJsonText refuses longer lists as it parses: the points of a path of kMaxMovePieces Bezier
// pieces (3n + 1) must still fit.
static_assert(kMaxJsonArrayElements >= 3 * kMaxMovePieces + 1);

// Reads one JSON object whose keys form a closed set: constructing it throws InputError for a
// value that is not an object and for the first key not in `allowed`. The getters throw
// InputError with the member's pointer for a missing, mistyped or out-of-domain value.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string file, std::string pointer,
             std::initializer_list<const char*> allowed);

  bool Has(const char* key) const;
  const nlohmann::json& Get(const char* key) const;  // required, any type
  std::string PointerOf(const char* key) const { return JsonPointerAppend(pointer_, key); }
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
