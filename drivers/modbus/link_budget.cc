// LinkBudget: character times of RTU frames, summed over one send cycle, against the tick.
#include "glidepath/drivers/modbus/link_budget.h"

#include <cstdio>

namespace glidepath::drivers {

namespace {

constexpr int64_t kNsPerSecond = 1000000000;

// Frame sizes in bytes: address, function, fields, CRC.
int WriteRequestBytes(int registers) { return 9 + 2 * registers; }
constexpr int kWriteReplyBytes = 8;
constexpr int kReadRequestBytes = 8;
int ReadReplyBytes(int registers) { return 5 + 2 * registers; }

std::string Milliseconds(int64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f ms", static_cast<double>(ns) / 1e6);
  return text;
}

std::string Ordinal(uint32_t n) {
  if (n == 1) return "tick";
  const char* suffix = (n % 100 >= 11 && n % 100 <= 13) ? "th" : n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
  return std::to_string(n) + suffix + " tick";
}

}  // namespace

int64_t RtuTransactionNs(const LinkMap& link, int request_bytes, int reply_bytes, int reply_latency_us) {
  const int64_t bits_per_char = 1 + link.data_bits + (link.parity == 'N' ? 0 : 1) + link.stop_bits;
  const int64_t chars = request_bytes + reply_bytes;
  const int64_t wire_ns = (chars * bits_per_char * kNsPerSecond + link.baud - 1) / link.baud;
  const int64_t gap_ns =
      link.baud > 19200 ? 1750000 : (35 * bits_per_char * kNsPerSecond + 10LL * link.baud - 1) / (10LL * link.baud);
  return wire_ns + 2 * gap_ns + int64_t{reply_latency_us} * 1000;
}

LinkBudget PlanLinkBudget(const ModbusMap& map, uint32_t tick_hz) {
  LinkBudget budget;
  budget.tick_ns = kNsPerSecond / (tick_hz == 0 ? 1 : tick_hz);
  const int map_n = map.timing.send_every_ticks;
  const LinkMap& link = map.links[0];
  if (link.transport == Transport::kTcp) {
    budget.send_every_ticks = map_n > 0 ? static_cast<uint32_t>(map_n) : 1;
    return budget;
  }

  int64_t writes_ns = 0, polls_ns = 0;
  const int latency = map.timing.reply_latency_us;
  for (const DriveLayout& drive : map.drives) {
    const int registers = 2 * static_cast<int>(drive.axes.size());
    writes_ns += RtuTransactionNs(link, WriteRequestBytes(registers), kWriteReplyBytes, latency);
    for (const DriveLayout::ReadBlock& read : drive.reads) {
      polls_ns += RtuTransactionNs(link, kReadRequestBytes, ReadReplyBytes(read.count), latency);
    }
  }
  budget.cycle_ns = writes_ns + polls_ns / map.timing.status_every_sends;
  const int64_t needed = (budget.cycle_ns + budget.tick_ns - 1) / budget.tick_ns;
  const std::string what = link.Label() + " at " + std::to_string(link.baud) + " baud: one send to " +
                           std::to_string(map.drives.size()) + (map.drives.size() == 1 ? " drive" : " drives") +
                           " takes about " + Milliseconds(budget.cycle_ns);
  if (map_n > 0) {
    budget.send_every_ticks = static_cast<uint32_t>(map_n);
    if (map_n < needed) {
      budget.warnings.push_back(what + ", but the map sends every " + Ordinal(budget.send_every_ticks) + " (" +
                                Milliseconds(budget.tick_ns * map_n) +
                                "): the tick rate asks for more than the link can carry, so ticks will run late; "
                                "set send_every_ticks to " + std::to_string(needed) + " or more");
    }
  } else {
    budget.send_every_ticks = static_cast<uint32_t>(needed < 1 ? 1 : needed);
    if (budget.send_every_ticks > 1) {
      budget.warnings.push_back(what + ", more than the " + Milliseconds(budget.tick_ns) + " tick: sending every " +
                                Ordinal(budget.send_every_ticks) + " (" +
                                std::to_string(tick_hz / budget.send_every_ticks) + " Hz)");
    }
  }
  return budget;
}

}  // namespace glidepath::drivers
