// DigitalOutput and DigitalInput: single lines (enable, step, direction, trigger; e-stop, limit, home).
#pragma once

#include "glidepath/base/result.h"
#include "glidepath/base/status.h"

namespace glidepath {

// One output line. `active` is the logical level; the implementation applies active-low.
class DigitalOutput {
 public:
  // Returns: kOk; kUnavailable when the line cannot be driven.
  virtual Status Set(bool active) = 0;

 protected:
  ~DigitalOutput() = default;
};

// One input line, read as its logical (debounced, active-low-corrected) level.
class DigitalInput {
 public:
  // Returns: the level; kUnavailable when the line cannot be read.
  virtual Result<bool> Read() = 0;

 protected:
  ~DigitalInput() = default;
};

}  // namespace glidepath
