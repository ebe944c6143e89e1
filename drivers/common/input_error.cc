// InputError's message: "FILE: /pointer: message", the pointer left out when empty.
#include "glidepath/drivers/input_error.h"

#include <utility>

namespace glidepath {

namespace {
std::string Compose(const std::string& file, const std::string& pointer, const std::string& message) {
  std::string out = file;
  if (!pointer.empty()) out += ": " + pointer;
  return out + ": " + message;
}
}  // namespace

InputError::InputError(std::string file, std::string pointer, std::string message)
    : std::runtime_error(Compose(file, pointer, message)),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      message_(std::move(message)) {}

}  // namespace glidepath
