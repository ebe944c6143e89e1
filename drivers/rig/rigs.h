// The rig factories, one per driver this build has (private).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "glidepath/drivers/rig/hardware_rig.h"

namespace glidepath::drivers {

std::unique_ptr<HardwareRig> CreateModbusRig(const std::string& path, const std::vector<std::string>& axis_names,
                                             uint32_t tick_hz);
std::unique_ptr<HardwareRig> CreateGpioRig(const std::string& path, const std::vector<std::string>& axis_names);

}  // namespace glidepath::drivers
