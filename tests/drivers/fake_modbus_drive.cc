// FakeModbusDrive: serves requests with libmodbus, records targets, runs the plant, injects faults.
#include "fake_modbus_drive.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "glidepath/drivers/modbus/register_codec.h"

namespace glidepath::drivers::testing {

namespace {

constexpr int kRegisters = 128;
constexpr int kPollMs = 10;

bool Readable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, kPollMs) > 0 && (p.revents & POLLIN) != 0;
}

int Word(const uint8_t* p) { return p[0] << 8 | p[1]; }

int32_t ReadInt32(const modbus_mapping_t* m, int address, WordOrder order) {
  const uint16_t words[2] = {m->tab_registers[address], m->tab_registers[address + 1]};
  return GetInt32(words, order);
}

void WriteInt32(modbus_mapping_t* m, int address, WordOrder order, int32_t value) {
  PutInt32(value, order, &m->tab_registers[address]);
}

}  // namespace

FakeModbusDrive::FakeModbusDrive(std::vector<FakeSlave> slaves, FakeScript script) : script_(script) {
  for (FakeSlave& config : slaves) {
    SlaveState state;
    state.registers = modbus_mapping_new(0, 0, kRegisters, kRegisters);
    state.received.resize(config.axes.size());
    for (const FakeAxis& axis : config.axes) {
      WriteInt32(state.registers, axis.target, axis.order, axis.start);
      WriteInt32(state.registers, axis.actual, axis.order, axis.start);
    }
    state.config = std::move(config);
    slaves_.push_back(std::move(state));
  }
}

std::unique_ptr<FakeModbusDrive> FakeModbusDrive::StartTcp(std::vector<FakeSlave> slaves, FakeScript script) {
  std::unique_ptr<FakeModbusDrive> fake(new FakeModbusDrive(std::move(slaves), script));
  fake->ctx_ = modbus_new_tcp("127.0.0.1", 0);  // port 0: the kernel picks a free one
  if (fake->ctx_ == nullptr) throw std::runtime_error("modbus_new_tcp failed");
  fake->listen_fd_ = modbus_tcp_listen(fake->ctx_, 1);
  if (fake->listen_fd_ < 0) throw std::runtime_error(std::string("listen: ") + modbus_strerror(errno));
  sockaddr_in address{};
  socklen_t size = sizeof address;
  getsockname(fake->listen_fd_, reinterpret_cast<sockaddr*>(&address), &size);
  fake->port_ = ntohs(address.sin_port);
  fake->thread_ = std::thread([f = fake.get()] { f->ServeTcp(); });
  return fake;
}

std::unique_ptr<FakeModbusDrive> FakeModbusDrive::StartRtu(FakeSlave slave, FakeScript script) {
  const int id = slave.id;
  std::vector<FakeSlave> one;
  one.push_back(std::move(slave));
  std::unique_ptr<FakeModbusDrive> fake(new FakeModbusDrive(std::move(one), script));
  termios raw{};
  cfmakeraw(&raw);
  char name[128] = {};
  if (openpty(&fake->pty_master_, &fake->pty_slave_, name, &raw, nullptr) != 0) {
    throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
  }
  fake->device_ = name;
  fake->ctx_ = modbus_new_rtu(name, 115200, 'N', 8, 1);
  if (fake->ctx_ == nullptr) throw std::runtime_error("modbus_new_rtu failed");
  modbus_set_slave(fake->ctx_, id);
  // The server speaks on the pty's master side; the driver opens the slave side by name.
  modbus_set_socket(fake->ctx_, fake->pty_master_);
  modbus_set_indication_timeout(fake->ctx_, 0, 200000);
  fake->thread_ = std::thread([f = fake.get()] { f->ServeRtu(); });
  return fake;
}

FakeModbusDrive::~FakeModbusDrive() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  for (int fd : {client_fd_, listen_fd_, pty_master_, pty_slave_}) {
    if (fd >= 0) close(fd);
  }
  if (ctx_ != nullptr) modbus_free(ctx_);  // not modbus_close: the descriptors are closed above
  for (SlaveState& s : slaves_) modbus_mapping_free(s.registers);
}

void FakeModbusDrive::ServeTcp() {
  uint8_t request[MODBUS_TCP_MAX_ADU_LENGTH];
  while (!stop_) {
    if (client_fd_ < 0) {
      if (Readable(listen_fd_)) client_fd_ = modbus_tcp_accept(ctx_, &listen_fd_);
      continue;
    }
    if (!Readable(client_fd_)) continue;
    const int length = modbus_receive(ctx_, request);
    if (length < 0) {  // the driver closed the connection (or sent garbage): wait for the next
      close(client_fd_);
      client_fd_ = -1;
      continue;
    }
    if (length == 0) continue;
    if (!Handle(request, length)) {
      // Killed: the connection and the listening socket go away, as when the drive loses power.
      close(client_fd_);
      close(listen_fd_);
      client_fd_ = listen_fd_ = -1;
      return;
    }
  }
}

void FakeModbusDrive::ServeRtu() {
  uint8_t request[MODBUS_RTU_MAX_ADU_LENGTH];
  while (!stop_) {
    if (!Readable(pty_master_)) continue;
    const int length = modbus_receive(ctx_, request);
    if (length <= 0) continue;  // a garbled frame or another slave's request
    if (!Handle(request, length)) return;  // killed: the bus stays, nobody answers
  }
}

bool FakeModbusDrive::SleepUnlessStopped(int ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) {
    if (stop_) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

FakeModbusDrive::SlaveState* FakeModbusDrive::Find(int id) {
  for (SlaveState& s : slaves_) {
    if (s.config.id == id) return &s;
  }
  return nullptr;
}

const FakeModbusDrive::SlaveState& FakeModbusDrive::Get(int id) const {
  for (const SlaveState& s : slaves_) {
    if (s.config.id == id) return s;
  }
  throw std::out_of_range("no fake slave " + std::to_string(id));
}

bool FakeModbusDrive::Handle(const uint8_t* request, int length) {
  const int header = modbus_get_header_length(ctx_);
  const int unit = request[header - 1];
  const int function = request[header];
  std::unique_lock<std::mutex> lock(mutex_);
  SlaveState* slave = Find(unit);
  if (slave == nullptr) return true;  // nobody at that address: no answer
  ++requests_;
  slave->functions.push_back(function);

  // The fault starts with a target write, and then affects every request.
  if (script_.fault != FakeFault::kNone && function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS &&
      target_writes_ >= script_.after_target_writes) {
    fault_started_ = true;
  }
  if (fault_started_) {
    switch (script_.fault) {
      case FakeFault::kDie:
        return false;
      case FakeFault::kException:
        modbus_reply_exception(ctx_, request, static_cast<unsigned>(script_.exception_code));
        return true;
      case FakeFault::kFaultBit:
        for (const FakeAxis& axis : slave->config.axes) {
          slave->registers->tab_registers[axis.status] = 1u << 3;
          slave->registers->tab_registers[axis.fault_code] = 0x7500;
        }
        break;
      case FakeFault::kSlowReplyOnce:
        if (slow_reply_served_) break;
        slow_reply_served_ = true;
        [[fallthrough]];
      case FakeFault::kSlowReply:
        lock.unlock();
        if (!SleepUnlessStopped(script_.reply_delay_ms)) return true;
        lock.lock();
        break;
      case FakeFault::kNone:
        break;
    }
  }

  modbus_reply(ctx_, request, length, slave->registers);
  if (function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS) {
    const int start = Word(request + header + 1);
    const int count = Word(request + header + 3);
    slave->write_sizes.push_back(count);
    bool wrote_target = false;
    for (size_t i = 0; i < slave->config.axes.size(); ++i) {
      const FakeAxis& axis = slave->config.axes[i];
      if (axis.target >= start && axis.target + 1 < start + count) {
        slave->received[i].push_back(ReadInt32(slave->registers, axis.target, axis.order));
        wrote_target = true;
      }
    }
    if (wrote_target) ++target_writes_;
  } else if (function == MODBUS_FC_WRITE_SINGLE_REGISTER) {
    slave->single_writes.emplace_back(Word(request + header + 1), static_cast<uint16_t>(Word(request + header + 3)));
  }
  StepPlant();
  return true;
}

void FakeModbusDrive::StepPlant() {
  for (SlaveState& s : slaves_) {
    modbus_mapping_t* m = s.registers;
    for (const FakeAxis& axis : s.config.axes) {
      const bool faulted = (m->tab_registers[axis.status] >> 3 & 1u) != 0;
      const bool enabled = axis.enable < 0 || m->tab_registers[axis.enable] == axis.enabled_value;
      if (faulted || !enabled) continue;
      const int64_t target = ReadInt32(m, axis.target, axis.order);
      const int64_t actual = ReadInt32(m, axis.actual, axis.order);
      int64_t step = target - actual;
      if (step > axis.max_step) step = axis.max_step;
      if (step < -axis.max_step) step = -axis.max_step;
      WriteInt32(m, axis.actual, axis.order, static_cast<int32_t>(actual + step));
    }
    std::memcpy(m->tab_input_registers, m->tab_registers, sizeof(uint16_t) * kRegisters);
  }
}

std::vector<int32_t> FakeModbusDrive::ReceivedTargets(int slave, size_t axis) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Get(slave).received.at(axis);
}

std::vector<int> FakeModbusDrive::WriteRequestSizes(int slave) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Get(slave).write_sizes;
}

std::vector<std::pair<int, uint16_t>> FakeModbusDrive::SingleWrites(int slave) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Get(slave).single_writes;
}

int32_t FakeModbusDrive::Actual(int slave, size_t axis) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const SlaveState& s = Get(slave);
  const FakeAxis& a = s.config.axes.at(axis);
  return ReadInt32(s.registers, a.actual, a.order);
}

int32_t FakeModbusDrive::Target(int slave, size_t axis) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const SlaveState& s = Get(slave);
  const FakeAxis& a = s.config.axes.at(axis);
  return ReadInt32(s.registers, a.target, a.order);
}

void FakeModbusDrive::SetStatus(int slave, size_t axis, uint16_t value) {
  std::lock_guard<std::mutex> lock(mutex_);
  SlaveState* s = Find(slave);
  s->registers->tab_registers[s->config.axes.at(axis).status] = value;
  std::memcpy(s->registers->tab_input_registers, s->registers->tab_registers, sizeof(uint16_t) * kRegisters);
}

std::vector<int> FakeModbusDrive::Functions(int slave) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Get(slave).functions;
}

int FakeModbusDrive::requests_served() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requests_;
}

}  // namespace glidepath::drivers::testing
