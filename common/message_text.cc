// JsonPointerAppend and MessageNumber: one escaping and one number format for every message.
#include "glidepath/common/message_text.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace glidepath {

std::string JsonPointerAppend(const std::string& pointer, const std::string& token) {
  std::string out = pointer + "/";
  for (const char c : token) {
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

std::string JsonPointerAppend(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

std::string MessageNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[32];  // the shortest round trip of a double needs at most 24 characters
  const std::to_chars_result end = std::to_chars(text, text + sizeof text, value);
  if (end.ec != std::errc()) return "?";  // cannot happen with 32 characters
  return std::string(text, end.ptr);
}

}  // namespace glidepath
