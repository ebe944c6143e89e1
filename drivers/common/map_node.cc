// MapNode: field lookup and type/range checks that name the field on failure.
#include "glidepath/drivers/map_node.h"

#include <utility>

#include "glidepath/drivers/input_error.h"
#include "glidepath/common/input_file.h"
#include "glidepath/common/message_text.h"
#include "glidepath/common/strict_json.h"

namespace glidepath::drivers {

namespace {

const char* TypeName(const nlohmann::json& v) { return v.type_name(); }

}  // namespace

nlohmann::json LoadMapFile(const std::string& path) {
  return ParseMapText(ReadInputFile(path), path);
}

nlohmann::json ParseMapText(const std::string& text, const std::string& file) { return ParseJsonText(text, file); }

MapNode::MapNode(const nlohmann::json& value, std::string file, std::string pointer)
    : value_(&value), file_(std::move(file)), pointer_(std::move(pointer)) {}

void MapNode::Fail(const std::string& message) const { throw InputError(file_, pointer_, message); }

void MapNode::RequireObject() const {
  if (!value_->is_object()) Fail(std::string("must be an object (is ") + TypeName(*value_) + ")");
}

MapNode MapNode::operator[](const char* key) const {
  RequireObject();
  const std::string child = JsonPointerAppend(pointer_, key);
  auto it = value_->find(key);
  if (it == value_->end()) throw InputError(file_, child, "required field is missing");
  return MapNode(*it, file_, child);
}

std::optional<MapNode> MapNode::Find(const char* key) const {
  RequireObject();
  auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return MapNode(*it, file_, JsonPointerAppend(pointer_, key));
}

void MapNode::AllowOnly(std::initializer_list<const char*> keys) const {
  RequireObject();
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    bool known = it.key() == "comment";  // any object may carry a note for its reader

    for (const char* k : keys) known = known || it.key() == k;
    if (known) continue;
    std::string list;
    for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
    throw InputError(file_, JsonPointerAppend(pointer_, it.key()),
                   "unknown field (the fields here are: " + list + ")");
  }
}

size_t MapNode::size() const {
  if (!value_->is_array()) Fail(std::string("must be an array (is ") + TypeName(*value_) + ")");
  return value_->size();
}

MapNode MapNode::operator[](size_t index) const {
  if (index >= size()) Fail("has no element " + std::to_string(index));
  return MapNode((*value_)[index], file_, JsonPointerAppend(pointer_, index));
}

int64_t MapNode::Integer(int64_t min, int64_t max) const {
  const std::string range = "must be in " + std::to_string(min) + ".." + std::to_string(max);
  if (value_->is_number_float()) {
    // A whole number past 64 bits (nlohmann keeps it as a double) is out of range, not a fraction.
    const double v = value_->get<double>();
    if (std::isfinite(v) && std::floor(v) == v) Fail(range + " (is " + MessageNumber(v) + ")");
    Fail("must be an integer (is a fraction)");
  }
  if (!value_->is_number_integer()) Fail(std::string("must be an integer (is ") + TypeName(*value_) + ")");
  // Unsigned JSON integers above INT64_MAX are out of every range we accept.
  if (value_->is_number_unsigned() && value_->get<uint64_t>() > static_cast<uint64_t>(INT64_MAX)) {
    Fail(range + " (is " + std::to_string(value_->get<uint64_t>()) + ")");
  }
  const int64_t v = value_->get<int64_t>();
  if (v < min || v > max) Fail(range + " (is " + std::to_string(v) + ")");
  return v;
}

bool MapNode::Boolean() const {
  if (!value_->is_boolean()) Fail(std::string("must be true or false (is ") + TypeName(*value_) + ")");
  return value_->get<bool>();
}

std::string MapNode::String() const {
  if (!value_->is_string()) Fail(std::string("must be a string (is ") + TypeName(*value_) + ")");
  std::string s = value_->get<std::string>();
  if (s.empty()) Fail("must not be empty");
  return s;
}

std::string MapNode::OneOf(std::initializer_list<const char*> choices) const {
  const std::string s = String();
  std::string list;
  for (const char* c : choices) {
    if (s == c) return s;
    list += (list.empty() ? "\"" : ", \"") + std::string(c) + "\"";
  }
  Fail("must be one of " + list + " (is \"" + s + "\")");
}

int64_t MapNode::IntegerOr(const char* key, int64_t fallback, int64_t min, int64_t max) const {
  const std::optional<MapNode> node = Find(key);
  return node ? node->Integer(min, max) : fallback;
}

bool MapNode::BooleanOr(const char* key, bool fallback) const {
  const std::optional<MapNode> node = Find(key);
  return node ? node->Boolean() : fallback;
}

}  // namespace glidepath::drivers
