// InputError: bad input from outside, named by file and JSON pointer, as the CLI prints it.
#pragma once

#include <stdexcept>
#include <string>

namespace glidepath::host {

// Thrown by host-side readers (scenario, plan, maps) for input that is wrong; the CLI catches it,
// prints `glidepath: error: FILE: /json/pointer: message` and exits with status 2.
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

}  // namespace glidepath::host
