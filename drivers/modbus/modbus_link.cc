// ModbusLink: libmodbus calls, errno classification, and the retry/reconnect policy.
#include "modbus_link.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace glidepath::drivers {

namespace {

bool IsException(int err) { return err >= EMBXILFUN && err <= EMBXGTAR; }

// The connection itself is gone: the next try must reopen it.
bool IsBrokenLink(int err) {
  switch (err) {
    case ECONNRESET: case EPIPE: case ECONNREFUSED: case ENOTCONN: case ECONNABORTED:
    case EBADF: case EIO: case ENETUNREACH: case EHOSTUNREACH: case ENXIO:
      return true;
    default:
      return false;
  }
}

void SetTimeout(modbus_t* ctx, int ms, int (*set)(modbus_t*, uint32_t, uint32_t)) {
  set(ctx, static_cast<uint32_t>(ms / 1000), static_cast<uint32_t>(ms % 1000) * 1000u);
}

}  // namespace

ModbusLink::ModbusLink(const LinkMap& link, const LinkTiming& timing)
    : label_(link.Label()), timing_(timing), tcp_(link.transport == Transport::kTcp),
      reconnects_left_(timing.reconnects) {
  if (link.transport == Transport::kTcp) {
    const std::string service = std::to_string(link.port);
    ctx_ = modbus_new_tcp_pi(link.host.c_str(), service.c_str());
  } else {
    ctx_ = modbus_new_rtu(link.device.c_str(), link.baud, link.parity, link.data_bits, link.stop_bits);
  }
  if (ctx_ == nullptr) {
    create_error_ = std::string("cannot create the libmodbus context: ") + modbus_strerror(errno);
    return;
  }
  // The retry policy is ours (Transact), not libmodbus's.
  modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE);
  SetTimeout(ctx_, timing.response_timeout_ms, modbus_set_response_timeout);
  SetTimeout(ctx_, timing.byte_timeout_ms, modbus_set_byte_timeout);
}

ModbusLink::~ModbusLink() {
  Close();
  if (ctx_ != nullptr) modbus_free(ctx_);
}

bool ModbusLink::Open(std::string* error) {
  if (ctx_ == nullptr) {
    *error = create_error_;
    return false;
  }
  if (connected_) return true;
  if (modbus_connect(ctx_) != 0) {
    *error = std::string("cannot connect: ") + modbus_strerror(errno);
    return false;
  }
  connected_ = true;
  return true;
}

void ModbusLink::Close() {
  if (ctx_ != nullptr && connected_) modbus_close(ctx_);
  connected_ = false;
  resync_pending_ = false;
}

bool ModbusLink::Resync(std::string* error) {
  resync_pending_ = false;
  ++counters_.resyncs;
  if (modbus_connect(ctx_) != 0) {
    *error = std::string("reopening after a late reply: ") + modbus_strerror(errno);
    return false;
  }
  connected_ = true;
  return true;
}

bool ModbusLink::Reconnect(std::string* error) {
  if (reconnects_left_ == 0) {
    *error = "the connection is lost and the map's reconnects (" + std::to_string(timing_.reconnects) +
             ") are used up";
    return false;
  }
  --reconnects_left_;
  ++counters_.reconnects;
  std::this_thread::sleep_for(std::chrono::milliseconds(timing_.reconnect_delay_ms));
  if (modbus_connect(ctx_) != 0) {
    *error = std::string("reconnecting: ") + modbus_strerror(errno);
    return false;
  }
  connected_ = true;
  return true;
}

template <typename Request>
bool ModbusLink::Transact(int slave, bool single_try, Request request, std::string* error) {
  if (ctx_ == nullptr) {
    *error = create_error_;
    return false;
  }
  const int tries = single_try ? 1 : 1 + timing_.retries;
  std::string last;
  bool timed_out = false;
  for (int attempt = 0; attempt < tries; ++attempt) {
    if (attempt > 0) ++counters_.retries;
    if (!connected_ && resync_pending_) {
      if (!Resync(&last)) continue;
    } else if (!connected_) {
      if (single_try) {
        last = "the connection is lost";
        break;
      }
      if (!Reconnect(&last)) continue;
    }
    modbus_set_slave(ctx_, slave);
    ++counters_.requests;
    errno = 0;
    if (request() >= 0) return true;
    const int err = errno;
    last = modbus_strerror(err);
    if (IsException(err)) {
      if (err == EMBXSBUSY) continue;  // the drive asks to be asked again
      *error = "exception reply: " + last + " (exception code " + std::to_string(err - MODBUS_ENOBASE) + ")";
      return false;
    }
    timed_out = err == ETIMEDOUT;
    if (timed_out) ++counters_.timeouts;
    if (IsBrokenLink(err)) {
      Close();
    } else if (tcp_ && (timed_out || err == EMBBADDATA)) {
      Close();
      resync_pending_ = true;
    } else {
      modbus_flush(ctx_);  // a late or garbled reply must not answer the next request
    }
  }
  *error = std::string(timed_out ? "no answer" : "failed") + " after " + std::to_string(tries) +
           (tries == 1 ? " try (" : " tries (") + last + ")";
  return false;
}

bool ModbusLink::WriteRegisters(int slave, int address, const std::vector<uint16_t>& values, bool single_try,
                                std::string* error) {
  const int count = static_cast<int>(values.size());
  return Transact(slave, single_try, [&] { return modbus_write_registers(ctx_, address, count, values.data()); },
                  error);
}

bool ModbusLink::WriteRegister(int slave, int address, uint16_t value, bool single_try, std::string* error) {
  return Transact(slave, single_try, [&] { return modbus_write_register(ctx_, address, value); }, error);
}

bool ModbusLink::ReadRegisters(int slave, RegisterTable table, int address, int count, uint16_t* out,
                               bool single_try, std::string* error) {
  return Transact(slave, single_try, [&] {
    return table == RegisterTable::kInput ? modbus_read_input_registers(ctx_, address, count, out)
                                          : modbus_read_registers(ctx_, address, count, out);
  }, error);
}

}  // namespace glidepath::drivers
