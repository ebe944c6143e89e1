// SetpointSink: a servo drive, a stepper output or a bus of them, fed one tick at a time.
#pragma once

#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/devices/setpoint.h"

namespace glidepath {

// Implemented by the fakes in host_sim/ and the real drivers in drivers/. The destructor is
// protected and not virtual, so that no deleting destructor (and no operator delete) is linked.
class SetpointSink {
 public:
  // Hands over the setpoints of tick `tick`, one entry per axis the sink drives, in axis order.
  // Returns:
  //   kOk: accepted.
  //   kInvalidArgument: the number of axes is not the number the sink drives.
  //   kUnavailable: the device did not answer or reports a fault; the driver keeps the details.
  virtual Status Write(uint64_t tick, Span<const AxisSetpoint> axes) = 0;

 protected:
  ~SetpointSink() = default;
};

}  // namespace glidepath
