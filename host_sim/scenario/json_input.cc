// Strict JSON input: file reading, parsing with duplicate keys refused, closed-key objects.
#include "glidepath/host/scenario/json_input.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "glidepath/common/input_error.h"

namespace glidepath::host {

using nlohmann::json;

std::string ReadTextFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file, "", "cannot read");
  return text.str();
}

std::string PointerAppend(const std::string& pointer, const std::string& key) {
  std::string out = pointer + "/";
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

std::string PointerAppend(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

namespace {

// Tracks where the SAX-style callback is, so that a duplicate key can be named by its pointer.
struct Frame {
  bool is_array = false;
  std::size_t next_index = 0;   // arrays: the index of the next element
  std::string pointer;          // this container's pointer
  std::string last_key;         // objects: the key whose value comes next
  std::set<std::string> keys;   // objects: keys seen so far
};

std::string ChildPointer(const Frame& parent) {
  return parent.is_array ? PointerAppend(parent.pointer, parent.next_index)
                         : PointerAppend(parent.pointer, parent.last_key);
}

void ChildDone(std::vector<Frame>& stack) {
  if (!stack.empty() && stack.back().is_array) ++stack.back().next_index;
}

// Line and column (both from 1) of a byte offset, for syntax errors.
std::string Position(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

json ParseJsonText(const std::string& text, const std::string& file) {
  std::vector<Frame> stack;
  std::string duplicate_pointer;
  auto callback = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start: {
        // Each frame holds its pointer, so unbounded nesting would cost memory quadratic in the
        // depth (and nlohmann copies recurse): refuse it before it grows.
        if (stack.size() >= kMaxJsonDepth) {
          throw InputError(file, ChildPointer(stack.back()),
                           "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        }
        Frame frame;
        frame.is_array = event == json::parse_event_t::array_start;
        frame.pointer = stack.empty() ? std::string() : ChildPointer(stack.back());
        stack.push_back(std::move(frame));
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        ChildDone(stack);
        break;
      case json::parse_event_t::key: {
        Frame& object = stack.back();
        object.last_key = parsed.get<std::string>();
        if (!object.keys.insert(object.last_key).second && duplicate_pointer.empty()) {
          duplicate_pointer = PointerAppend(object.pointer, object.last_key);
        }
        break;
      }
      case json::parse_event_t::value:
        ChildDone(stack);
        break;
    }
    return true;
  };
  json result;
  try {
    result = json::parse(text, callback);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's message is "[json.exception.parse_error.101] parse error at ...: detail".
    const std::size_t colon = what.find(": ");
    const std::string detail = colon == std::string::npos ? what : what.substr(colon + 2);
    throw InputError(file, "", "invalid JSON at " + Position(text, e.byte == 0 ? 0 : e.byte - 1) +
                                   ": " + detail);
  } catch (const json::out_of_range& e) {
    // A number beyond a double's range ("1e400"): nlohmann gives no position, only the number.
    const std::string what = e.what();
    const std::size_t colon = what.find("] ");
    throw InputError(file, "", "invalid JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  if (!duplicate_pointer.empty()) {
    throw InputError(file, duplicate_pointer, "duplicate key");
  }
  return result;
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
      throw InputError(file_, PointerAppend(pointer_, it.key()),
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
