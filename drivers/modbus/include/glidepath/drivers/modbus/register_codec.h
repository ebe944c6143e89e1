// Register codec: int32 positions in two 16-bit registers, and the counts/drive-unit scale.
#pragma once

#include <cstdint>
#include <optional>

#include "glidepath/drivers/modbus/modbus_map.h"

namespace glidepath::drivers {

// Two's complement in two registers, in the map's word order.
void PutInt32(int32_t value, WordOrder order, uint16_t out[2]);
int32_t GetInt32(const uint16_t in[2], WordOrder order);

// counts * numerator / denominator, rounded to nearest (ties away from zero); nothing when the
// result does not fit the drive's 32-bit register.
std::optional<int32_t> CountsToDrive(int32_t counts, const Scale& scale);
// The inverse, for actual positions: drive * denominator / numerator, rounded the same way.
std::optional<int32_t> DriveToCounts(int32_t drive, const Scale& scale);

}  // namespace glidepath::drivers
