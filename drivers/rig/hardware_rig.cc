// HardwareRig: the --driver flag, and the choice of rig among the drivers this build has.
#include "glidepath/drivers/rig/hardware_rig.h"

#include "glidepath/drivers/input_error.h"
#include "rigs.h"

namespace glidepath::drivers {

DriverChoice ParseDriverFlag(const std::string& flag) {
  DriverChoice choice;
  const auto with_map = [&](const std::string& prefix, DriverChoice::Kind kind) {
    if (flag.compare(0, prefix.size(), prefix) != 0) return false;
    choice.kind = kind;
    choice.map_path = flag.substr(prefix.size());
    if (choice.map_path.empty()) {
      throw InputError("--driver", "", "\"" + flag + "\" needs a map file: " + prefix + "MAPFILE");
    }
    return true;
  };
  if (flag == "sim") return choice;
  if (with_map("modbus:", DriverChoice::Kind::kModbus) || with_map("gpio:", DriverChoice::Kind::kGpio)) return choice;
  throw InputError("--driver", "", "\"" + flag + "\" is not a driver: use sim, modbus:MAPFILE or gpio:MAPFILE");
}

std::unique_ptr<HardwareRig> HardwareRig::Create(const DriverChoice& choice,
                                                 [[maybe_unused]] const std::vector<std::string>& axis_names,
                                                 [[maybe_unused]] uint32_t tick_hz) {
  switch (choice.kind) {
    case DriverChoice::Kind::kModbus:
#if GLIDEPATH_HAVE_MODBUS
      return CreateModbusRig(choice.map_path, axis_names, tick_hz);
#else
      throw InputError("--driver", "", "this build has no Modbus driver (libmodbus-dev was missing when it was configured)");
#endif
    case DriverChoice::Kind::kGpio:
#if GLIDEPATH_HAVE_GPIO
      return CreateGpioRig(choice.map_path, axis_names);
#else
      throw InputError("--driver", "", "this build has no GPIO driver (libgpiod-dev was missing when it was configured)");
#endif
    case DriverChoice::Kind::kSim:
      break;
  }
  throw InputError("--driver", "", "sim runs on the fakes of host_sim, not on a hardware rig");
}

}  // namespace glidepath::drivers
