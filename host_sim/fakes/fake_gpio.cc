// FakeGpio: levels, edge logs and listeners for output lines; driven levels for input lines.
#include "glidepath/host/fakes/fake_gpio.h"

#include <utility>

#include "glidepath/base/assert.h"

namespace glidepath::host {

FakeOutputLine::FakeOutputLine(const FakeGpioBank& bank, std::string name, bool active_low)
    : bank_(bank), name_(std::move(name)), active_low_(active_low) {}

Status FakeOutputLine::Set(bool active) {
  if (fail_writes_) return Status::Unavailable();
  if (active == active_) return Status::Ok();
  active_ = active;
  if (active) {
    ++activations_;
  } else {
    ++deactivations_;
  }
  if (record_edges_) edges_.push_back(GpioEdge{bank_.time_ns(), active});
  if (listener_) listener_(active);
  return Status::Ok();
}

FakeInputLine::FakeInputLine(std::string name, bool active_low)
    : name_(std::move(name)), active_low_(active_low) {}

Result<bool> FakeInputLine::Read() {
  ++reads_;
  if (fail_reads_) return Status::Unavailable();
  return physical_ != active_low_;
}

FakeOutputLine& FakeGpioBank::AddOutput(const std::string& name, bool active_low) {
  GLIDEPATH_ASSERT(outputs_.count(name) == 0);
  auto line = std::make_unique<FakeOutputLine>(*this, name, active_low);
  FakeOutputLine& ref = *line;
  outputs_.emplace(name, std::move(line));
  return ref;
}

FakeInputLine& FakeGpioBank::AddInput(const std::string& name, bool active_low) {
  GLIDEPATH_ASSERT(inputs_.count(name) == 0);
  auto line = std::make_unique<FakeInputLine>(name, active_low);
  FakeInputLine& ref = *line;
  inputs_.emplace(name, std::move(line));
  return ref;
}

FakeOutputLine* FakeGpioBank::output(const std::string& name) const {
  const auto it = outputs_.find(name);
  return it == outputs_.end() ? nullptr : it->second.get();
}

FakeInputLine* FakeGpioBank::input(const std::string& name) const {
  const auto it = inputs_.find(name);
  return it == inputs_.end() ? nullptr : it->second.get();
}

}  // namespace glidepath::host
