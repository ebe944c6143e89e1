// HardwareRig: what `glidepath run --driver modbus:MAP|gpio:MAP` drives, behind the device interfaces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/devices/digital_io.h"
#include "glidepath/devices/setpoint_sink.h"

namespace glidepath::drivers {

struct DriverChoice {
  enum class Kind { kSim, kModbus, kGpio };
  Kind kind = Kind::kSim;
  std::string map_path;  // modbus and gpio
};

// Parses the --driver flag: "sim", "modbus:MAPFILE" or "gpio:MAPFILE". Throws
// InputError("--driver", "", message) for anything else.
DriverChoice ParseDriverFlag(const std::string& flag);

// The real machine of a run: every axis behind one SetpointSink, in the scenario's axis order
// (the map's axes are matched to the scenario's by name, in any order), and the GPIO lines by
// role where the driver has them. The caller's loop per tick: read estop()/limits, Write the
// setpoints to sink(), drive trigger(); at the end Finish(); on any failure Stop() and print
// error(). Not thread-safe.
class HardwareRig {
 public:
  // Loads the map and builds the driver: a Modbus map is checked (no I/O yet); a GPIO map has
  // its chips opened and its lines requested. Throws InputError naming the map file and field when
  // the map is wrong, when its axes are not the scenario's, or (GPIO) a chip or line is missing;
  // InputError("--driver", ...) when this build has no such driver.
  static std::unique_ptr<HardwareRig> Create(const DriverChoice& choice, const std::vector<std::string>& axis_names,
                                             uint32_t tick_hz);
  virtual ~HardwareRig() = default;

  // What the CLI prints before the run (the Modbus link budget).
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Readies the machine for a plan that starts at `start_counts` (scenario order). Modbus:
  // connects, checks every drive is out of fault and stands within its tolerance of the start
  // (max_following_error_counts, else the settle tolerance), enables. GPIO: declares the
  // steppers to stand at the start (they have no feedback: home first), enables.
  // Returns: kOk; kInvalidArgument (wrong number of axes); kUnavailable (error() says why).
  virtual Status Start(Span<const int32_t> start_counts) = 0;

  // Every axis, scenario order. Write's kUnavailable: error() says which device and why.
  virtual SetpointSink& sink() = 0;

  // After the last tick: Modbus sends a held-back last setpoint and waits for the drives to
  // settle. Returns: kOk; kUnavailable (error()).
  virtual Status Finish() = 0;

  // Best effort, after a failure or at the end: disables the drives. Never fails; problems are
  // appended to error().
  virtual void Stop() = 0;

  // The first failure, one line: "modbus drive \"slide\" (slave 1 on ...): register 0 ...".
  virtual std::string error() const = 0;

  // Lines by role; nullptr when the driver has none (Modbus has no GPIO lines).
  virtual DigitalInput* estop() { return nullptr; }
  virtual DigitalInput* limit_min(size_t /*axis*/) { return nullptr; }
  virtual DigitalInput* limit_max(size_t /*axis*/) { return nullptr; }
  virtual DigitalInput* home(size_t /*axis*/) { return nullptr; }
  virtual DigitalOutput* trigger() { return nullptr; }

 protected:
  std::vector<std::string> warnings_;
};

}  // namespace glidepath::drivers
