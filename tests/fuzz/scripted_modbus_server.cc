// ScriptedModbusServer: Modbus TCP framing by hand (MBAP header + PDU), answers from the script.
#include "scripted_modbus_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace glidepath::fuzz {

namespace {

[[noreturn]] void Die(const char* what) {
  std::perror(what);
  std::abort();
}

// Waits until `fd` is readable or the wake pipe is; false when woken (or on error).
bool WaitReadable(int fd, int wake) {
  pollfd fds[2] = {{fd, POLLIN, 0}, {wake, POLLIN, 0}};
  for (;;) {
    const int n = poll(fds, 2, -1);
    if (n < 0) return false;
    if (fds[1].revents != 0) return false;
    if (fds[0].revents != 0) return true;
  }
}

bool ReadExact(int fd, int wake, uint8_t* out, size_t size) {
  size_t got = 0;
  while (got < size) {
    if (!WaitReadable(fd, wake)) return false;
    const ssize_t n = recv(fd, out + got, size - got, 0);
    if (n <= 0) return false;
    got += static_cast<size_t>(n);
  }
  return true;
}

void SendAll(int fd, const std::vector<uint8_t>& bytes) {
  size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;  // the client went away; it will notice
    sent += static_cast<size_t>(n);
  }
}

void PutWord(std::vector<uint8_t>& out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v & 0xFF));
}

uint16_t WordAt(const uint8_t* p) { return static_cast<uint16_t>(p[0] << 8 | p[1]); }

}  // namespace

ScriptedModbusServer::ScriptedModbusServer() : image_(65536, 0) {
  listen_fd_ = socket(AF_INET, SOCK_STREAM, 0);
  if (listen_fd_ < 0) Die("socket");
  const int one = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) Die("bind");
  if (listen(listen_fd_, 8) != 0) Die("listen");
  socklen_t length = sizeof address;
  if (getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) Die("getsockname");
  port_ = ntohs(address.sin_port);
}

ScriptedModbusServer::~ScriptedModbusServer() {
  Stop();
  close(listen_fd_);
}

void ScriptedModbusServer::Start(const uint8_t* script, size_t size) {
  Stop();
  // Connections the last run's client opened but the last server never took (a reconnect just
  // before Stop) would eat this script's first bytes: close them unread, so runs stay independent.
  for (;;) {
    pollfd pending = {listen_fd_, POLLIN, 0};
    if (poll(&pending, 1, 0) <= 0) break;
    const int stale = accept(listen_fd_, nullptr, nullptr);
    if (stale < 0) break;
    close(stale);
  }
  script_.assign(script, script + size);
  next_ = 0;
  std::fill(image_.begin(), image_.end(), 0);
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) Die("pipe");
  wake_read_ = pipe_fds[0];
  wake_write_ = pipe_fds[1];
  thread_ = std::thread([this] { Serve(); });
}

void ScriptedModbusServer::Stop() {
  if (!thread_.joinable()) return;
  const uint8_t byte = 1;
  if (write(wake_write_, &byte, 1) != 1) Die("write");  // stays readable: wakes every wait
  thread_.join();
  close(wake_read_);
  close(wake_write_);
  wake_read_ = wake_write_ = -1;
}

bool ScriptedModbusServer::Next(uint8_t* byte) {
  if (next_ >= script_.size()) return false;
  *byte = script_[next_++];
  return true;
}

uint16_t ScriptedModbusServer::NextWord() {
  uint8_t high = 0, low = 0;
  if (!Next(&high) || !Next(&low)) return 0;
  return static_cast<uint16_t>(high << 8 | low);
}

void ScriptedModbusServer::Serve() {
  for (;;) {
    if (!WaitReadable(listen_fd_, wake_read_)) return;
    const int fd = accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) continue;
    // With the script used up the drive is dead: every connection is closed at once.
    if (next_ < script_.size()) ServeClient(fd);
    close(fd);
  }
}

void ScriptedModbusServer::ServeClient(int fd) {
  for (;;) {
    uint8_t header[7];
    if (!ReadExact(fd, wake_read_, header, sizeof header)) return;
    const size_t length = WordAt(header + 4);  // unit id + PDU
    if (length < 2 || length > 254) return;
    uint8_t pdu[254];
    if (!ReadExact(fd, wake_read_, pdu, length - 1)) return;
    const size_t pdu_size = length - 1;
    uint8_t control = 0;
    if (!Next(&control)) return;

    std::vector<uint8_t> reply_pdu;
    const uint8_t function = pdu[0];
    switch (control % 6) {
      case 0:
      case 1: {
        const bool from_image = control % 6 == 1;
        if ((function == 3 || function == 4) && pdu_size >= 5) {
          const uint16_t start = WordAt(pdu + 1);
          const uint16_t count = WordAt(pdu + 3);
          if (count > 125) return;  // no real server answers that; the client must not ask
          reply_pdu = {function, static_cast<uint8_t>(2 * count)};
          for (uint16_t i = 0; i < count; ++i) {
            PutWord(reply_pdu, from_image ? image_[static_cast<uint16_t>(start + i)] : NextWord());
          }
        } else if (function == 16 && pdu_size >= 6) {
          const uint16_t start = WordAt(pdu + 1);
          const uint16_t count = WordAt(pdu + 3);
          for (uint16_t i = 0; i < count && 6u + 2u * i + 1u < pdu_size; ++i) {
            image_[static_cast<uint16_t>(start + i)] = WordAt(pdu + 6 + 2 * i);
          }
          reply_pdu.assign(pdu, pdu + 5);
        } else if (function == 6 && pdu_size >= 5) {
          image_[WordAt(pdu + 1)] = WordAt(pdu + 3);
          reply_pdu.assign(pdu, pdu + 5);
        } else {
          reply_pdu = {static_cast<uint8_t>(function | 0x80), 1};  // illegal function
        }
        break;
      }
      case 2: {
        uint8_t code = 0;
        Next(&code);
        reply_pdu = {static_cast<uint8_t>(function | 0x80), code};
        break;
      }
      case 3: {
        uint8_t count = 0;
        Next(&count);
        std::vector<uint8_t> raw;
        for (uint8_t i = 0, b = 0; i < count % 32 && Next(&b); ++i) raw.push_back(b);
        SendAll(fd, raw);
        continue;
      }
      case 4:
        continue;  // silence
      default:
        return;  // hang up
    }
    std::vector<uint8_t> frame = {header[0], header[1], 0, 0};
    PutWord(frame, static_cast<uint16_t>(reply_pdu.size() + 1));
    frame.push_back(header[6]);
    frame.insert(frame.end(), reply_pdu.begin(), reply_pdu.end());
    SendAll(fd, frame);
  }
}

}  // namespace glidepath::fuzz
