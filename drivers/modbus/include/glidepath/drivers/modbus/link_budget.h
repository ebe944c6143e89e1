// LinkBudget: how often the link can carry a full set of setpoints at the given tick rate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "glidepath/drivers/modbus/modbus_map.h"

namespace glidepath::drivers {

struct LinkBudget {
  uint32_t send_every_ticks = 1;  // the driver sends the setpoints of every Nth tick
  int64_t tick_ns = 0;
  int64_t cycle_ns = 0;  // RTU: estimated bus time of one send (writes, plus polls averaged); TCP: 0
  std::vector<std::string> warnings;
};

// RTU: one send writes every slave's target block; every status_every_sends-th send also reads
// each slave's status/actual blocks. Each request and reply costs its characters on the wire
// (start, data, parity and stop bits) plus the 3.5-character silence that ends a frame (fixed at
// 1.75 ms above 19200 baud, as the Modbus serial line specification says) plus the drive's
// reply latency. N is the map's send_every_ticks, or the smallest N whose ticks hold one send;
// a warning says when sends are decimated, and when the map's N is too small for the link.
// TCP: N is the map's value, or 1.
LinkBudget PlanLinkBudget(const ModbusMap& map, uint32_t tick_hz);

// The bus time of one RTU request/reply pair, for the budget and its tests.
int64_t RtuTransactionNs(const LinkMap& link, int request_bytes, int reply_bytes, int reply_latency_us);

}  // namespace glidepath::drivers
