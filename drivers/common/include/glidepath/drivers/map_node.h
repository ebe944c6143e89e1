// MapNode: a JSON value that knows its file and JSON pointer, with checked accessors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace glidepath::drivers {

// Reads and parses a map file. Throws InputError(path, "", ...) when it cannot be read or is not
// JSON.
nlohmann::json LoadMapFile(const std::string& path);
// Parses a map's text strictly (ParseJsonText): InputError for a syntax error, a key given twice
// (at its pointer) or nesting deeper than kMaxJsonDepth.
nlohmann::json ParseMapText(const std::string& text, const std::string& file);

// Every accessor throws InputError(file, pointer, message) naming the exact field that is wrong, so
// that readers stay short: `int slave = node["slave"].Integer(1, 247);`.
class MapNode {
 public:
  MapNode(const nlohmann::json& value, std::string file, std::string pointer = "");

  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }

  // Objects. operator[] requires the field; Find returns nothing when it is absent.
  MapNode operator[](const char* key) const;
  std::optional<MapNode> Find(const char* key) const;
  // Rejects any field not listed (a misspelt field must not be silently ignored); a "comment"
  // field is allowed everywhere.
  void AllowOnly(std::initializer_list<const char*> keys) const;

  // Arrays.
  size_t size() const;
  MapNode operator[](size_t index) const;

  // Scalars.
  int64_t Integer(int64_t min, int64_t max) const;
  bool Boolean() const;
  std::string String() const;  // non-empty
  std::string OneOf(std::initializer_list<const char*> choices) const;

  // An optional integer field with its default.
  int64_t IntegerOr(const char* key, int64_t fallback, int64_t min, int64_t max) const;
  bool BooleanOr(const char* key, bool fallback) const;

  [[noreturn]] void Fail(const std::string& message) const;

 private:
  void RequireObject() const;
  const nlohmann::json* value_;
  std::string file_;
  std::string pointer_;
};

}  // namespace glidepath::drivers
