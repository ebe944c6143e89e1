// ModbusMap reader: fields, ranges, and the per-slave layout (one write block, merged reads).
#include "glidepath/drivers/modbus/modbus_map.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "glidepath/drivers/input_error.h"
#include "glidepath/drivers/map_node.h"

namespace glidepath::drivers {

namespace {

constexpr int kMaxAxes = 64;
constexpr int kMaxReadRegisters = 125;   // the protocol's limit for one read request
constexpr int kStandardBauds[] = {1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600};

int Int(const MapNode& node, int64_t min, int64_t max) { return static_cast<int>(node.Integer(min, max)); }

LinkMap ReadTcp(const MapNode& node) {
  node.AllowOnly({"host", "port"});
  LinkMap link;
  link.transport = Transport::kTcp;
  link.host = node["host"].String();
  link.port = static_cast<int>(node.IntegerOr("port", 502, 1, 65535));
  return link;
}

LinkMap ReadRtu(const MapNode& node) {
  node.AllowOnly({"device", "baud", "parity", "data_bits", "stop_bits"});
  LinkMap link;
  link.transport = Transport::kRtu;
  link.device = node["device"].String();
  const MapNode baud = node["baud"];
  link.baud = Int(baud, 1, 4000000);
  if (std::find(std::begin(kStandardBauds), std::end(kStandardBauds), link.baud) == std::end(kStandardBauds)) {
    std::string list;
    for (int b : kStandardBauds) list += (list.empty() ? "" : ", ") + std::to_string(b);
    baud.Fail("is not a standard serial rate (" + list + ")");
  }
  if (auto parity = node.Find("parity")) {
    const std::string p = parity->OneOf({"none", "even", "odd"});
    link.parity = p == "none" ? 'N' : p == "even" ? 'E' : 'O';
  }
  link.data_bits = static_cast<int>(node.IntegerOr("data_bits", 8, 7, 8));
  link.stop_bits = static_cast<int>(node.IntegerOr("stop_bits", 1, 1, 2));
  return link;
}

// Pipelining is the default on RTU, where one send spans several ticks.
LinkTiming ReadTiming(const MapNode& link, bool rtu) {
  LinkTiming t;
  t.response_timeout_ms = static_cast<int>(link.IntegerOr("response_timeout_ms", t.response_timeout_ms, 1, 10000));
  t.byte_timeout_ms = static_cast<int>(link.IntegerOr("byte_timeout_ms", t.byte_timeout_ms, 0, 10000));
  t.retries = static_cast<int>(link.IntegerOr("retries", t.retries, 0, 10));
  t.reconnects = static_cast<int>(link.IntegerOr("reconnects", t.reconnects, 0, 100));
  t.reconnect_delay_ms = static_cast<int>(link.IntegerOr("reconnect_delay_ms", t.reconnect_delay_ms, 0, 10000));
  t.reply_latency_us = static_cast<int>(link.IntegerOr("reply_latency_us", t.reply_latency_us, 0, 1000000));
  t.send_every_ticks = static_cast<int>(link.IntegerOr("send_every_ticks", t.send_every_ticks, 0, 100000));
  t.status_every_sends = static_cast<int>(link.IntegerOr("status_every_sends", t.status_every_sends, 1, 100000));
  t.pipelined = link.BooleanOr("pipelined", rtu);
  return t;
}

RegisterRef ReadRegister(const MapNode& node, int width) {
  RegisterRef r;
  r.address = Int(node["register"], 0, 65536 - width);
  if (auto table = node.Find("table")) {
    r.table = table->OneOf({"holding", "input"}) == "input" ? RegisterTable::kInput : RegisterTable::kHolding;
  }
  return r;
}

std::vector<uint16_t> ReadValues(const MapNode& node, size_t min_count) {
  const size_t n = node.size();
  if (n < min_count || n > 8) node.Fail("must list " + std::to_string(min_count) + " to 8 register values");
  std::vector<uint16_t> values;
  for (size_t i = 0; i < n; ++i) values.push_back(static_cast<uint16_t>(node[i].Integer(0, 65535)));
  return values;
}

struct AxisReader {
  std::map<std::pair<std::string, int>, size_t> endpoint_links;  // TCP endpoints seen so far

  AxisMap Read(const MapNode& node, ModbusMap& out) {
    node.AllowOnly({"name", "slave", "endpoint", "word_order", "scale", "target_position", "actual_position",
                    "status", "fault_code", "enable", "max_following_error_counts"});
    AxisMap axis;
    axis.name = node["name"].String();
    const bool rtu = out.links[0].transport == Transport::kRtu;
    // RTU addresses 1..247 (0 is broadcast); a TCP unit id may be anything a gateway routes.
    axis.slave = rtu ? Int(node["slave"], 1, 247) : Int(node["slave"], 0, 255);
    if (auto endpoint = node.Find("endpoint")) {
      if (rtu) endpoint->Fail("only a TCP map can give an axis its own endpoint");
      LinkMap link = ReadTcp(*endpoint);
      const auto key = std::make_pair(link.host, link.port);
      auto it = endpoint_links.find(key);
      if (it == endpoint_links.end()) {
        it = endpoint_links.emplace(key, out.links.size()).first;
        out.links.push_back(link);
      }
      axis.link = it->second;
    } else if (!rtu) {
      axis.link = endpoint_links.at({out.links[0].host, out.links[0].port});
    }
    if (auto order = node.Find("word_order")) {
      axis.word_order = order->OneOf({"high_first", "low_first"}) == "low_first" ? WordOrder::kLowFirst
                                                                                 : WordOrder::kHighFirst;
    }
    if (auto scale = node.Find("scale")) {
      scale->AllowOnly({"numerator", "denominator"});
      const MapNode num = (*scale)["numerator"];
      axis.scale.numerator = num.Integer(-1000000000, 1000000000);
      if (axis.scale.numerator == 0) num.Fail("must not be 0");
      axis.scale.denominator = (*scale)["denominator"].Integer(1, 1000000000);
    }
    const MapNode target = node["target_position"];
    target.AllowOnly({"register"});
    axis.target_register = Int(target["register"], 0, 65534);
    const MapNode actual = node["actual_position"];
    actual.AllowOnly({"register", "table"});
    axis.actual = ReadRegister(actual, 2);
    const MapNode status = node["status"];
    status.AllowOnly({"register", "table", "fault_bit"});
    axis.status = ReadRegister(status, 1);
    axis.fault_bit = Int(status["fault_bit"], 0, 15);
    if (auto code = node.Find("fault_code")) {
      code->AllowOnly({"register", "table"});
      axis.has_fault_code = true;
      axis.fault_code = ReadRegister(*code, 1);
    }
    if (auto enable = node.Find("enable")) {
      enable->AllowOnly({"register", "on", "off"});
      axis.has_enable = true;
      axis.enable.address = Int((*enable)["register"], 0, 65535);
      axis.enable.on = ReadValues((*enable)["on"], 1);
      if (auto off = enable->Find("off")) axis.enable.off = ReadValues(*off, 0);
    }
    axis.max_following_error = node.IntegerOr("max_following_error_counts", 0, 0, INT32_MAX);
    return axis;
  }
};

std::string Registers(int start, int count) {
  return std::to_string(start) + "-" + std::to_string(start + count - 1);
}

// An enable register inside the slave's target block would be overwritten by every setpoint
// (and the drive would see each enable write as a jump of the position).
void CheckEnableBesideTargets(const MapNode& at, const AxisMap& axis, const DriveLayout& drive, const ModbusMap& map) {
  for (size_t t : drive.axes) {
    const AxisMap& target = map.axes[t];
    if (axis.enable.address < target.target_register || axis.enable.address > target.target_register + 1) continue;
    at.Fail("enable register " + std::to_string(axis.enable.address) + " is one of the target position registers of \"" +
            target.name + "\" (" + Registers(target.target_register, 2) + ") on slave " + std::to_string(drive.slave) +
            ": every setpoint would overwrite it");
  }
}

// Groups the axes by slave and checks that each slave's targets make one contiguous block.
void BuildLayout(const MapNode& axes_node, ModbusMap& map) {
  std::map<std::pair<size_t, int>, size_t> drive_of;  // (link, slave) -> index into map.drives
  for (size_t i = 0; i < map.axes.size(); ++i) {
    const AxisMap& axis = map.axes[i];
    auto it = drive_of.find({axis.link, axis.slave});
    if (it == drive_of.end()) {
      it = drive_of.emplace(std::make_pair(axis.link, axis.slave), map.drives.size()).first;
      DriveLayout drive;
      drive.link = axis.link;
      drive.slave = axis.slave;
      map.drives.push_back(drive);
    }
    DriveLayout& drive = map.drives[it->second];
    drive.label += (drive.label.empty() ? "" : "+") + axis.name;
    drive.axes.push_back(i);
  }

  for (DriveLayout& drive : map.drives) {
    std::sort(drive.axes.begin(), drive.axes.end(), [&](size_t a, size_t b) {
      return map.axes[a].target_register < map.axes[b].target_register;
    });
    drive.target_start = map.axes[drive.axes.front()].target_register;
    for (size_t k = 1; k < drive.axes.size(); ++k) {
      const AxisMap& prev = map.axes[drive.axes[k - 1]];
      const AxisMap& axis = map.axes[drive.axes[k]];
      if (axis.target_register == prev.target_register + 2) continue;
      const std::string what = axis.target_register < prev.target_register + 2 ? "overlap" : "are not adjacent";
      axes_node[drive.axes[k]]["target_position"]["register"].Fail(
          "the target positions of \"" + prev.name + "\" (registers " + Registers(prev.target_register, 2) +
          ") and \"" + axis.name + "\" (registers " + Registers(axis.target_register, 2) + ") on slave " +
          std::to_string(drive.slave) + " " + what +
          ": one slave's axes must have adjacent target registers, written by one request");
    }

    // Status (1 register) and actual position (2) of every axis, merged into contiguous reads.
    for (RegisterTable table : {RegisterTable::kHolding, RegisterTable::kInput}) {
      std::vector<int> addresses;
      for (size_t a : drive.axes) {
        const AxisMap& axis = map.axes[a];
        if (axis.status.table == table) addresses.push_back(axis.status.address);
        if (axis.actual.table == table) {
          addresses.push_back(axis.actual.address);
          addresses.push_back(axis.actual.address + 1);
        }
      }
      std::sort(addresses.begin(), addresses.end());
      addresses.erase(std::unique(addresses.begin(), addresses.end()), addresses.end());
      for (int address : addresses) {
        if (!drive.reads.empty()) {
          DriveLayout::ReadBlock& last = drive.reads.back();
          if (last.table == table && last.start + last.count == address && last.count < kMaxReadRegisters) {
            ++last.count;
            continue;
          }
        }
        drive.reads.push_back({table, address, 1});
      }
    }

    for (size_t a : drive.axes) {
      const AxisMap& axis = map.axes[a];
      if (!axis.has_enable) continue;
      CheckEnableBesideTargets(axes_node[a]["enable"]["register"], axis, drive, map);
      bool seen = false;
      for (const EnableRegister& e : drive.enables) {
        if (e.address != axis.enable.address) continue;
        seen = true;
        if (e.on != axis.enable.on || e.off != axis.enable.off) {
          axes_node[a]["enable"].Fail("slave " + std::to_string(drive.slave) + " has enable register " +
                                      std::to_string(e.address) +
                                      " with other values for another axis; one register, one sequence");
        }
      }
      if (!seen) drive.enables.push_back(axis.enable);
    }
  }
}

}  // namespace

std::string LinkMap::Label() const {
  if (transport == Transport::kTcp) return "tcp " + host + ":" + std::to_string(port);
  return "rtu " + device;
}

ModbusMap ParseModbusMap(const nlohmann::json& json, const std::string& file) {
  const MapNode root(json, file);
  root.AllowOnly({"link", "settle", "axes"});
  ModbusMap map;
  map.file = file;

  const MapNode link = root["link"];
  link.AllowOnly({"tcp", "rtu", "response_timeout_ms", "byte_timeout_ms", "retries", "reconnects",
                  "reconnect_delay_ms", "reply_latency_us", "send_every_ticks", "status_every_sends",
                  "pipelined"});
  const auto tcp = link.Find("tcp");
  const auto rtu = link.Find("rtu");
  if (tcp.has_value() == rtu.has_value()) link.Fail("must have exactly one of \"tcp\" and \"rtu\"");
  map.links.push_back(tcp ? ReadTcp(*tcp) : ReadRtu(*rtu));
  map.timing = ReadTiming(link, map.links[0].transport == Transport::kRtu);
  if (map.links[0].transport == Transport::kTcp && map.timing.reply_latency_us != 0) {
    link["reply_latency_us"].Fail("only an RTU link has a reply latency in its budget");
  }

  if (auto settle = root.Find("settle")) {
    settle->AllowOnly({"tolerance_counts", "timeout_ms", "poll_interval_ms"});
    map.settle.tolerance_counts = settle->IntegerOr("tolerance_counts", map.settle.tolerance_counts, 0, INT32_MAX);
    map.settle.timeout_ms = static_cast<int>(settle->IntegerOr("timeout_ms", map.settle.timeout_ms, 1, 600000));
    map.settle.poll_interval_ms =
        static_cast<int>(settle->IntegerOr("poll_interval_ms", map.settle.poll_interval_ms, 0, 1000));
  }

  const MapNode axes = root["axes"];
  if (axes.size() == 0 || axes.size() > static_cast<size_t>(kMaxAxes)) {
    axes.Fail("must list 1 to " + std::to_string(kMaxAxes) + " axes");
  }
  AxisReader reader;
  if (map.links[0].transport == Transport::kTcp) {
    reader.endpoint_links[{map.links[0].host, map.links[0].port}] = 0;
  }
  for (size_t i = 0; i < axes.size(); ++i) {
    AxisMap axis = reader.Read(axes[i], map);
    for (const AxisMap& other : map.axes) {
      if (other.name == axis.name) axes[i]["name"].Fail("\"" + axis.name + "\" names two axes");
    }
    map.axes.push_back(std::move(axis));
  }
  BuildLayout(axes, map);
  return map;
}

ModbusMap LoadModbusMap(const std::string& path) { return ParseModbusMap(LoadMapFile(path), path); }

}  // namespace glidepath::drivers
