// ScriptedModbusServer: a Modbus TCP server on 127.0.0.1 whose every answer comes from fuzz bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

namespace glidepath::fuzz {

// For each request it receives, the server takes one control byte from the script and answers:
//   0, 1  a well-formed reply; read registers hold script bytes (0) or the register image (1),
//         which the writes update, so that the fuzzer can also find runs that succeed
//   2     an exception reply with the next script byte as its code
//   3     up to 31 raw bytes from the script (a garbled or foreign frame)
//   4     no answer at all (the client times out)
//   5     closes the connection
// When the script runs out it closes every connection at once: the drive has died.
class ScriptedModbusServer {
 public:
  ScriptedModbusServer();  // listens on a free port; the socket lives as long as the server
  ~ScriptedModbusServer();
  ScriptedModbusServer(const ScriptedModbusServer&) = delete;
  ScriptedModbusServer& operator=(const ScriptedModbusServer&) = delete;

  int port() const { return port_; }

  // Serves `script` (copied) on a thread until Stop().
  void Start(const uint8_t* script, size_t size);
  void Stop();

 private:
  void Serve();
  void ServeClient(int fd);
  bool Next(uint8_t* byte);
  uint16_t NextWord();

  int listen_fd_ = -1;
  int wake_read_ = -1;
  int wake_write_ = -1;
  int port_ = 0;
  std::vector<uint8_t> script_;
  size_t next_ = 0;
  std::vector<uint16_t> image_;  // holding registers 0..65535, written by the client's writes
  std::thread thread_;
};

}  // namespace glidepath::fuzz
