// InputError: bad input from outside (a scenario, a plan blob, a driver map, a flag), named by
// file and JSON pointer; the one error type of every reader, host and drivers alike.
#pragma once

#include <stdexcept>
#include <string>

// It lives here, in common/ (the library glidepath_input_error), below both layers that read
// outside input: drivers/ and host_sim/, neither of which sees the other's headers. It is in
// namespace glidepath, so that glidepath::host and glidepath::drivers code both name it InputError.
namespace glidepath {

// Thrown by the scenario, plan and map readers, and by opening a device a map names (a missing
// GPIO chip). what() is "FILE: /json/pointer: message" (the pointer left out when empty), one
// line: control characters in any part are written as escapes (\n, \t, \xHH); message() is the
// escaped message, pointer() the exact pointer. The CLI prints `glidepath: error: ` and what(),
// and exits with status 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string pointer, std::string message);

  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string pointer_;
  std::string message_;
};

}  // namespace glidepath
