// Register maps shared by the fake drive and the driver in the Modbus tests.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "fake_modbus_drive.h"

namespace glidepath::drivers::testing {

// Axis k of a slave: target at 2k (adjacent, one write), actual at 10+2k, status 20+k (fault bit
// 3), fault code 30+k, enable register 40 (on 6, 7, 15; off 0).
inline FakeAxis FakeAxisAt(size_t k, WordOrder order = WordOrder::kHighFirst) {
  FakeAxis a;
  a.target = static_cast<int>(2 * k);
  a.actual = static_cast<int>(10 + 2 * k);
  a.status = static_cast<int>(20 + k);
  a.fault_code = static_cast<int>(30 + k);
  a.enable = 40;
  a.enabled_value = 15;
  a.order = order;
  return a;
}

// The map entry that matches FakeAxisAt(k).
inline nlohmann::json AxisJson(const std::string& name, int slave, size_t k, const std::string& word_order = "high_first") {
  const int i = static_cast<int>(k);
  return {{"name", name},
          {"slave", slave},
          {"word_order", word_order},
          {"target_position", {{"register", 2 * i}}},
          {"actual_position", {{"register", 10 + 2 * i}}},
          {"status", {{"register", 20 + i}, {"fault_bit", 3}}},
          {"fault_code", {{"register", 30 + i}}},
          {"enable", {{"register", 40}, {"on", {6, 7, 15}}, {"off", {0}}}}};
}

inline nlohmann::json TcpMap(int port, nlohmann::json axes) {
  return {{"link", {{"tcp", {{"host", "127.0.0.1"}, {"port", port}}},
                    {"response_timeout_ms", 100},
                    {"retries", 1},
                    {"reconnects", 2},
                    {"reconnect_delay_ms", 5}}},
          {"settle", {{"tolerance_counts", 0}, {"timeout_ms", 2000}, {"poll_interval_ms", 0}}},
          {"axes", std::move(axes)}};
}

inline nlohmann::json RtuMap(const std::string& device, nlohmann::json axes) {
  return {{"link", {{"rtu", {{"device", device}, {"baud", 115200}, {"parity", "none"}}},
                    {"response_timeout_ms", 100},
                    {"retries", 1}}},
          {"settle", {{"tolerance_counts", 0}, {"timeout_ms", 2000}, {"poll_interval_ms", 0}}},
          {"axes", std::move(axes)}};
}

}  // namespace glidepath::drivers::testing
