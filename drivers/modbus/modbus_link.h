// ModbusLink: one libmodbus connection with the map's timeouts, retries and reconnects (private).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <modbus.h>

#include "glidepath/drivers/modbus/modbus_driver.h"
#include "glidepath/drivers/modbus/modbus_map.h"

namespace glidepath::drivers {

// Every request goes through Transact: up to 1 + retries tries; a timeout or a garbled reply
// flushes the line before the next try (over TCP it reopens the socket instead, since a late
// reply would otherwise answer the next request), a broken connection is reopened (within the
// run's reconnect budget), and an exception reply ends the request at once (except "busy", which
// is retried). Errors come back as text for the driver's fault message.
class ModbusLink {
 public:
  ModbusLink(const LinkMap& link, const LinkTiming& timing);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  const std::string& label() const { return label_; }

  // Returns false with *error when the link cannot be opened.
  bool Open(std::string* error);
  void Close();

  // `single_try`: no retry, no reconnect (for best-effort requests such as Disable).
  bool WriteRegisters(int slave, int address, const std::vector<uint16_t>& values, bool single_try,
                      std::string* error);
  bool WriteRegister(int slave, int address, uint16_t value, bool single_try, std::string* error);
  bool ReadRegisters(int slave, RegisterTable table, int address, int count, uint16_t* out, bool single_try,
                     std::string* error);

  const ModbusLinkCounters& counters() const { return counters_; }

 private:
  template <typename Request>
  bool Transact(int slave, bool single_try, Request request, std::string* error);
  bool Reconnect(std::string* error);
  bool Resync(std::string* error);

  std::string label_;
  LinkTiming timing_;
  modbus_t* ctx_ = nullptr;
  std::string create_error_;
  bool tcp_ = false;
  bool connected_ = false;
  // The socket was closed on purpose after a timeout or a stray reply (TCP): the next try opens
  // a fresh one outside the reconnect budget, which is for links that were lost.
  bool resync_pending_ = false;
  int reconnects_left_ = 0;
  ModbusLinkCounters counters_;
};

}  // namespace glidepath::drivers
