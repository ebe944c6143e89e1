// MapError: a bad driver map (or bad device reply at open), named by file and JSON pointer.
#pragma once

#include <stdexcept>
#include <string>

namespace glidepath::drivers {

// Thrown by the drivers' map readers and by opening a device a map names (a missing GPIO chip).
// what() is "FILE: /json/pointer: message" (the pointer left out when empty), the format of
// glidepath::host::InputError, so that the CLI prints both the same way:
// `glidepath: error: FILE: /json/pointer: message`, exit status 2.
class MapError : public std::runtime_error {
 public:
  MapError(std::string file, std::string pointer, std::string message);

  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string pointer_;
  std::string message_;
};

}  // namespace glidepath::drivers
