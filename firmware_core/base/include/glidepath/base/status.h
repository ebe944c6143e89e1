// Status: the small, fixed set of error codes that every fallible core call returns.
#pragma once

#include <stdint.h>

namespace glidepath {

// The codes a core call can report. The set is closed: callers may switch on it exhaustively.
enum class StatusCode : uint8_t {
  kOk = 0,
  kInvalidArgument,  // An argument is outside the call's documented domain.
  kOutOfRange,       // A valid value outside a configured range (an axis index, a tick, a limit).
  kOverflow,         // A result would not fit its fixed-point format or accumulator.
  kCorruptData,      // Data from outside (a plan blob) fails its checksum, magic or structure.
  kEmpty,            // Nothing to take (an empty queue, a finished stream).
  kFull,             // No room (a full queue, a capacity exceeded).
  kUnavailable,      // A device does not answer or reports a fault; its driver says which.
};

// A status code with value semantics; [[nodiscard]] so that no failure is dropped silently.
class [[nodiscard]] Status {
 public:
  constexpr Status() = default;
  constexpr explicit Status(StatusCode code) : code_(code) {}

  static constexpr Status Ok() { return Status(); }
  static constexpr Status InvalidArgument() { return Status(StatusCode::kInvalidArgument); }
  static constexpr Status OutOfRange() { return Status(StatusCode::kOutOfRange); }
  static constexpr Status Overflow() { return Status(StatusCode::kOverflow); }
  static constexpr Status CorruptData() { return Status(StatusCode::kCorruptData); }
  static constexpr Status Empty() { return Status(StatusCode::kEmpty); }
  static constexpr Status Full() { return Status(StatusCode::kFull); }
  static constexpr Status Unavailable() { return Status(StatusCode::kUnavailable); }

  constexpr bool ok() const { return code_ == StatusCode::kOk; }
  constexpr StatusCode code() const { return code_; }

  // A stable lower-case name for messages and logs ("ok", "invalid argument", ...).
  constexpr const char* name() const {
    switch (code_) {
      case StatusCode::kOk: return "ok";
      case StatusCode::kInvalidArgument: return "invalid argument";
      case StatusCode::kOutOfRange: return "out of range";
      case StatusCode::kOverflow: return "overflow";
      case StatusCode::kCorruptData: return "corrupt data";
      case StatusCode::kEmpty: return "empty";
      case StatusCode::kFull: return "full";
      case StatusCode::kUnavailable: return "unavailable";
    }
    return "unknown";
  }

  // Discards the status on purpose; use only where a failure is harmless and say why.
  constexpr void IgnoreError() const {}

  friend constexpr bool operator==(Status a, Status b) { return a.code_ == b.code_; }
  friend constexpr bool operator!=(Status a, Status b) { return a.code_ != b.code_; }

 private:
  StatusCode code_ = StatusCode::kOk;
};

}  // namespace glidepath

// Returns the status of `expr` from the enclosing function if it is not ok.
#define GLIDEPATH_TRY(expr)                          \
  do {                                               \
    const ::glidepath::Status gp_try_status_ = (expr); \
    if (!gp_try_status_.ok()) return gp_try_status_; \
  } while (0)
