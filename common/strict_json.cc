// ParseJsonText: nlohmann's parser with a callback that tracks the pointer of every value.
#include "glidepath/common/strict_json.h"

#include <set>
#include <utility>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/common/input_file.h"
#include "glidepath/common/message_text.h"

namespace glidepath {

using nlohmann::json;

namespace {

// Tracks where the SAX-style callback is, so that a duplicate key can be named by its pointer.
struct Frame {
  bool is_array = false;
  std::size_t next_index = 0;  // arrays: the index of the next element
  std::string pointer;         // this container's pointer
  std::string last_key;        // objects: the key whose value comes next
  std::set<std::string> keys;  // objects: keys seen so far
};

std::string ChildPointer(const Frame& parent) {
  return parent.is_array ? JsonPointerAppend(parent.pointer, parent.next_index)
                         : JsonPointerAppend(parent.pointer, parent.last_key);
}

// Counts an array's element when it is complete, refusing one past kMaxJsonArrayElements.
void ChildDone(std::vector<Frame>& stack, const std::string& file) {
  if (stack.empty() || !stack.back().is_array) return;
  if (++stack.back().next_index > kMaxJsonArrayElements) {
    throw InputError(file, stack.back().pointer,
                     "an array of more than " + std::to_string(kMaxJsonArrayElements) +
                         " elements (the most any list in a scenario or map may hold)");
  }
}

}  // namespace

json ParseJsonText(const std::string& text, const std::string& file) {
  RefuseNulBytes(text, file);  // nlohmann's lexer takes a NUL for the end of the input
  std::vector<Frame> stack;
  std::string duplicate_pointer;
  std::size_t values = 0;
  auto callback = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    // Memory follows the values parsed, so the count is bounded as they come, not after.
    const bool new_value = event == json::parse_event_t::value ||
                           event == json::parse_event_t::object_start ||
                           event == json::parse_event_t::array_start;
    if (new_value && ++values > kMaxJsonValues) {
      throw InputError(file, stack.empty() ? std::string() : ChildPointer(stack.back()),
                       "more than " + std::to_string(kMaxJsonValues) + " JSON values in one file");
    }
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
        ChildDone(stack, file);
        break;
      case json::parse_event_t::key: {
        Frame& object = stack.back();
        object.last_key = parsed.get<std::string>();
        if (!object.keys.insert(object.last_key).second && duplicate_pointer.empty()) {
          duplicate_pointer = JsonPointerAppend(object.pointer, object.last_key);
        }
        break;
      }
      case json::parse_event_t::value:
        ChildDone(stack, file);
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
    // Named at the array or object being read when the text went wrong.
    const std::string where = stack.empty() ? std::string() : stack.back().pointer;
    throw InputError(
        file, where,
        "invalid JSON at " + LineAndColumn(text, e.byte == 0 ? 0 : e.byte - 1) + ": " + detail);
  } catch (const json::out_of_range& e) {
    // A number beyond a double's range ("1e400"): nlohmann gives no position, only the number.
    const std::string what = e.what();
    const std::size_t colon = what.find("] ");
    throw InputError(
        file, "", "invalid JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  if (!duplicate_pointer.empty()) {
    throw InputError(file, duplicate_pointer, "duplicate key");
  }
  return result;
}

}  // namespace glidepath
