// FakeGpio: output and input lines behind DigitalOutput / DigitalInput, with a test-side API.
#pragma once

#include <stdint.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "glidepath/devices/digital_io.h"

namespace glidepath::host {

class FakeGpioBank;

// One change of an output line, stamped with the bank's virtual time.
struct GpioEdge {
  int64_t time_ns = 0;
  bool active = false;  // the logical level after the change
};

// An output line. The runtime calls Set(active); the test reads the logical and the physical
// level, counts activations, and may keep the edge log or listen to every change (as Zephyr's
// gpio_emul does with its callbacks).
class FakeOutputLine final : public DigitalOutput {
 public:
  FakeOutputLine(const FakeGpioBank& bank, std::string name, bool active_low);

  // Returns: kOk; kUnavailable while FailWrites(true) is in force (the level does not change).
  Status Set(bool active) override;

  // Test side.
  const std::string& name() const { return name_; }
  bool active() const { return active_; }
  bool physical_level() const { return active_ != active_low_; }
  uint64_t activations() const { return activations_; }  // inactive → active changes
  uint64_t deactivations() const { return deactivations_; }
  const std::vector<GpioEdge>& edges() const { return edges_; }
  void set_record_edges(bool on) { record_edges_ = on; }  // off for step lines (millions of edges)
  void set_listener(std::function<void(bool active)> listener) { listener_ = std::move(listener); }
  void FailWrites(bool fail) { fail_writes_ = fail; }

 private:
  const FakeGpioBank& bank_;
  std::string name_;
  bool active_low_;
  bool active_ = false;
  bool record_edges_ = true;
  bool fail_writes_ = false;
  uint64_t activations_ = 0;
  uint64_t deactivations_ = 0;
  std::vector<GpioEdge> edges_;
  std::function<void(bool)> listener_;
};

// An input line. The runtime calls Read(); the test drives the level.
class FakeInputLine final : public DigitalInput {
 public:
  FakeInputLine(std::string name, bool active_low);

  // Returns: the logical level (physical level corrected for active-low); kUnavailable while
  // FailReads(true) is in force.
  Result<bool> Read() override;

  // Test side.
  const std::string& name() const { return name_; }
  void SetActive(bool active) { physical_ = active != active_low_; }
  void SetPhysicalLevel(bool high) { physical_ = high; }
  void FailReads(bool fail) { fail_reads_ = fail; }
  uint64_t reads() const { return reads_; }

 private:
  std::string name_;
  bool active_low_;
  bool physical_ = false;
  bool fail_reads_ = false;
  uint64_t reads_ = 0;
};

// A set of named lines sharing one virtual time, which the simulation sets every tick.
class FakeGpioBank {
 public:
  // Adds a line; asserts that the name is new. The reference stays valid for the bank's life.
  FakeOutputLine& AddOutput(const std::string& name, bool active_low = false);
  FakeInputLine& AddInput(const std::string& name, bool active_low = false);

  // The line of that name, or nullptr.
  FakeOutputLine* output(const std::string& name) const;
  FakeInputLine* input(const std::string& name) const;

  void set_time_ns(int64_t now_ns) { now_ns_ = now_ns; }
  int64_t time_ns() const { return now_ns_; }

 private:
  int64_t now_ns_ = 0;
  std::map<std::string, std::unique_ptr<FakeOutputLine>> outputs_;
  std::map<std::string, std::unique_ptr<FakeInputLine>> inputs_;
};

}  // namespace glidepath::host
