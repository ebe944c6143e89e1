// Fuzz target: the Modbus driver against a drive whose every reply comes from the fuzz input
// (well-formed with any register values, exceptions, garbled frames, silence, hang-ups), over
// real libmodbus TCP on 127.0.0.1. The driver must end every run in a controlled way: each call
// returns one of its documented codes, every failure leaves a sticky fault whose message names
// the drive; a crash, a sanitizer report, an assertion, an exception or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "finding.h"
#include "glidepath/drivers/modbus/modbus_driver.h"
#include "glidepath/drivers/modbus/modbus_map.h"
#include "scripted_modbus_server.h"

namespace {

namespace drivers = glidepath::drivers;
using glidepath::Status;
using glidepath::fuzz::Finding;

// Two slaves on one endpoint: x and y on slave 1 (one write, merged reads, a shared enable),
// z on slave 2 with input-table reads, the other word order, a reversing scale and a fault code.
drivers::ModbusMap FuzzMap(int port) {
  const auto axis = [](const char* name, int slave, int k) {
    return nlohmann::json{{"name", name},
                          {"slave", slave},
                          {"target_position", {{"register", 2 * k}}},
                          {"actual_position", {{"register", 10 + 2 * k}}},
                          {"status", {{"register", 20 + k}, {"fault_bit", 3}}},
                          {"fault_code", {{"register", 30 + k}}},
                          {"enable", {{"register", 40}, {"on", {6, 7, 15}}, {"off", {0}}}}};
  };
  nlohmann::json x = axis("x", 1, 0), y = axis("y", 1, 1), z = axis("z", 2, 0);
  x["scale"] = {{"numerator", 3}, {"denominator", 1}};
  x["max_following_error_counts"] = 1000;
  z["word_order"] = "low_first";
  z["scale"] = {{"numerator", -7}, {"denominator", 3}};
  z["actual_position"]["table"] = "input";
  z["status"]["table"] = "input";
  z.erase("enable");
  const nlohmann::json map = {
      {"link", {{"tcp", {{"host", "127.0.0.1"}, {"port", port}}},
                {"response_timeout_ms", 2}, {"retries", 1}, {"reconnects", 1}, {"reconnect_delay_ms", 0},
                {"status_every_sends", 2}}},
      {"settle", {{"tolerance_counts", 0}, {"timeout_ms", 1}, {"poll_interval_ms", 0}}},
      {"axes", {x, y, z}}};
  return drivers::ParseModbusMap(map, "fuzz_reply_map.json");
}

void CheckFault(const drivers::ModbusDriver& drive, const char* call) {
  if (!drive.fault()) Finding(std::string(call) + " failed without recording a fault");
  const std::string message = drive.fault()->Message();
  if (message.empty() || drive.fault()->drive.empty() || message.find(drive.fault()->drive) == std::string::npos) {
    Finding(std::string(call) + ": the fault message does not name the drive: " + message);
  }
}

void Expect(bool ok, const char* what) {
  if (!ok) Finding(what);
}

int32_t ReadInt32(const uint8_t*& data, size_t& size) {
  uint32_t v = 0;
  for (int i = 0; i < 4 && size > 0; ++i, ++data, --size) v |= uint32_t{*data} << (8 * i);
  return static_cast<int32_t>(v);
}

void Run(const uint8_t* data, size_t size) {
  static glidepath::fuzz::ScriptedModbusServer server;  // one listening socket for the whole run
  static const drivers::ModbusMap map = FuzzMap(server.port());

  // The first bytes choose the setpoints (any int32, so that scaling can overflow); the rest is
  // the drive's script.
  glidepath::AxisSetpoint setpoints[3];
  for (glidepath::AxisSetpoint& s : setpoints) s.position = ReadInt32(data, size);
  server.Start(data, size);
  {
    drivers::ModbusDriver drive(map, 1000);
    const Status opened = drive.Open();
    if (!opened.ok()) {
      Expect(opened == Status::Unavailable(), "Open returned an undocumented status");
      CheckFault(drive, "Open");
    } else {
      bool failed = false;
      for (uint64_t tick = 0; tick < 4 && !failed; ++tick) {
        glidepath::AxisSetpoint now[3];
        for (int a = 0; a < 3; ++a) {
          now[a] = setpoints[a];
          now[a].position = static_cast<int32_t>(static_cast<uint32_t>(now[a].position) >> tick);
        }
        const Status written = drive.Write(tick, glidepath::Span<const glidepath::AxisSetpoint>(now, 3));
        if (!written.ok()) {
          Expect(written == Status::Unavailable() || written == Status::OutOfRange(),
                 "Write returned an undocumented status");
          CheckFault(drive, "Write");
          // The fault is sticky.
          Expect(drive.Write(tick + 1, glidepath::Span<const glidepath::AxisSetpoint>(now, 3)) == Status::Unavailable(),
                 "Write after a fault did not return kUnavailable");
          failed = true;
        }
      }
      if (!failed) {
        const Status finished = drive.Finish();
        if (!finished.ok()) {
          Expect(finished == Status::Unavailable(), "Finish returned an undocumented status");
          CheckFault(drive, "Finish");
        } else {
          int32_t actual[3];
          const Status read = drive.ReadActualPositions(glidepath::Span<int32_t>(actual, 3));
          Expect(read.ok() || read == Status::Unavailable(), "ReadActualPositions returned an undocumented status");
          if (!read.ok()) CheckFault(drive, "ReadActualPositions");
        }
      }
    }
    if (std::getenv("GLIDEPATH_FUZZ_VERBOSE") != nullptr) {
      std::fprintf(stderr, "  sends %llu: %s\n", static_cast<unsigned long long>(drive.sends()),
                   drive.fault() ? drive.fault()->Message().c_str() : "no fault");
    }
    const Status disabled = drive.Disable();
    Expect(disabled.ok() || (disabled == Status::Unavailable() && !drive.disable_errors().empty()),
           "Disable failed without saying why");
  }
  server.Stop();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    Run(data, size);
  } catch (const std::exception& e) {
    Finding(std::string("exception from the Modbus driver: ") + e.what());
  }
  return 0;
}
