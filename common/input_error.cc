// InputError's message: "FILE: /pointer: message", the pointer left out when empty; and the
// control-character escaping it applies to every part (EscapeControlCharacters).
#include "glidepath/common/input_error.h"

#include <utility>

#include "glidepath/common/input_file.h"

namespace glidepath {

std::string EscapeControlCharacters(const std::string& text) {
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

namespace {

std::string Compose(const std::string& file, const std::string& pointer,
                    const std::string& message) {
  std::string out = EscapeControlCharacters(file);
  if (!pointer.empty()) out += ": " + EscapeControlCharacters(pointer);
  return out + ": " + message;
}

}  // namespace

InputError::InputError(std::string file, std::string pointer, std::string message)
    : std::runtime_error(Compose(file, pointer, EscapeControlCharacters(message))),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      message_(EscapeControlCharacters(message)) {}

}  // namespace glidepath
