// InputError's message: "FILE: /pointer: message", the pointer left out when empty.
#include "glidepath/common/input_error.h"

#include <utility>

namespace glidepath {

namespace {

// Control characters (a NUL or a newline inside a JSON key, say) written as escapes, so that the
// error stays one printable line and what(), a C string, holds all of it.
std::string OneLine(const std::string& text) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::string Compose(const std::string& file, const std::string& pointer, const std::string& message) {
  std::string out = OneLine(file);
  if (!pointer.empty()) out += ": " + OneLine(pointer);
  return out + ": " + message;
}

}  // namespace

InputError::InputError(std::string file, std::string pointer, std::string message)
    : std::runtime_error(Compose(file, pointer, OneLine(message))),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      message_(OneLine(message)) {}

}  // namespace glidepath
