// ParseJsonText: nlohmann's parser with a callback that tracks the pointer of every value.
#include "glidepath/drivers/strict_json.h"

#include <set>
#include <utility>
#include <vector>

#include "glidepath/drivers/input_error.h"
#include "glidepath/drivers/message_text.h"

namespace glidepath {

using nlohmann::json;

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
  return parent.is_array ? JsonPointerAppend(parent.pointer, parent.next_index)
                         : JsonPointerAppend(parent.pointer, parent.last_key);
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
          duplicate_pointer = JsonPointerAppend(object.pointer, object.last_key);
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
    // Named at the array or object being read when the text went wrong.
    const std::string where = stack.empty() ? std::string() : stack.back().pointer;
    throw InputError(file, where, "invalid JSON at " + Position(text, e.byte == 0 ? 0 : e.byte - 1) +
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

}  // namespace glidepath
