// DriveFault: why a Modbus run stopped: which drive, which register, what went wrong.
#pragma once

#include <string>

namespace glidepath::drivers {

struct DriveFault {
  std::string drive;          // the axis names of the slave, joined by '+'
  int slave = 0;
  std::string link;           // "tcp 127.0.0.1:502", "rtu /dev/ttyUSB0"
  int register_address = -1;  // -1: not about one register (connecting)
  std::string register_role;  // "target position", "status", "actual position", "enable", ...
  std::string error;          // "no answer after 2 tries (Connection timed out)", ...

  // `modbus drive "slide" (slave 1 on tcp 127.0.0.1:502): register 4 (status): fault bit 3 is set`
  std::string Message() const;
};

}  // namespace glidepath::drivers
