// DriveFault's message: drive, slave and link, then the register, then the error.
#include "glidepath/drivers/modbus/drive_fault.h"

namespace glidepath::drivers {

std::string DriveFault::Message() const {
  std::string out = "modbus drive \"" + drive + "\" (slave " + std::to_string(slave) + " on " + link + "): ";
  if (register_address >= 0) {
    out += "register " + std::to_string(register_address) + " (" + register_role + "): ";
  }
  return out + error;
}

}  // namespace glidepath::drivers
