// Fuzz target: plan.bin bytes → the core's PlanRunner (PlanReader validation, then the planner
// stage and the interpolator for a bounded number of ticks), with host-sized and firmware-sized
// buffers. Each call must return one of its documented codes and a validated plan must stream
// without tripping an assertion; a crash, a sanitizer report or a hang is a finding.
//
// The first input byte is a switch: when its low bit is 0 the CRC-32 at the end is recomputed
// before loading, so that mutations reach the structural checks behind the checksum (any single
// change is refused by the CRC alone). The same bytes (after the switch, as given) are also a
// link's byte stream for PlanRunner::LoadStream through a ChunkStream with a 1 KiB buffer, handed
// out a few bytes at a time: the chunk parser and the streamed reader see any bytes at all.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "finding.h"
#include "glidepath/plan/chunk_stream.h"
#include "glidepath/plan/crc32.h"
#include "glidepath/plan/plan_error.h"
#include "glidepath/planner/plan_runner.h"

namespace {

using glidepath::AxisSetpoint;
using glidepath::Span;
using glidepath::Status;
using glidepath::fuzz::Finding;

// How many ticks of an accepted plan to stream (bounded so that a plan of 2^32 ticks is no hang).
constexpr uint64_t kMaxTicks = 3000;

bool Documented(Status s, std::initializer_list<Status> allowed) {
  for (Status a : allowed) {
    if (s == a) return true;
  }
  return false;
}

template <typename Runner>
void LoadAndStream(Runner& runner, Span<const uint8_t> blob) {
  glidepath::PlanError error;
  const Status loaded = runner.Load(blob, &error);
  if (!loaded.ok()) {
    // Beyond the reader's codes, the first sample of the first move (kOverflow) and the
    // interpolator's start range (kOutOfRange) can refuse a plan the reader accepted.
    if (!Documented(loaded, {Status::CorruptData(), Status::Full(), Status::InvalidArgument(), Status::Overflow(),
                             Status::OutOfRange()})) {
      Finding(std::string("Load returned an undocumented status: ") + loaded.name());
    }
    if (error.field != glidepath::PlanField::kNone && error.status != loaded) Finding("PlanError disagrees with Load");
    if ((loaded == Status::CorruptData() || loaded == Status::Full()) && error.field == glidepath::PlanField::kNone) {
      Finding("a corrupt or oversized plan without the field that is wrong");
    }
    if (error.byte_offset > blob.size()) Finding("PlanError points past the blob");
    return;
  }
  const uint32_t axes = runner.axis_count();
  if (axes < 1 || axes > glidepath::kMaxPlanAxes) Finding("a loaded plan with a bad axis count");
  AxisSetpoint out[glidepath::kMaxPlanAxes];
  const uint64_t last = runner.last_tick() < kMaxTicks ? runner.last_tick() : kMaxTicks;
  for (uint64_t t = 0; t <= last; ++t) {
    const Status filled = runner.Fill();
    // A plan can pass validation and still fail in the planner stage (never one the host
    // certified): then the queue runs dry and the interpolator holds, which must stay safe.
    (void)filled;
    const glidepath::TickInfo info = runner.Tick(Span<AxisSetpoint>(out, axes));
    if (info.tick != t) Finding("ticks out of order");
  }
}

// The fuzz input as a link: up to `step` bytes per read, then the end.
class BytesLink final : public glidepath::ChunkLink {
 public:
  BytesLink(Span<const uint8_t> bytes, size_t step) : bytes_(bytes), step_(step) {}
  Status Read(uint8_t* out, size_t max, size_t* got) override {
    if (at_ == bytes_.size()) return Status::Empty();
    size_t n = bytes_.size() - at_;
    if (n > max) n = max;
    if (n > step_) n = step_;
    for (size_t i = 0; i < n; ++i) out[i] = bytes_[at_ + i];
    at_ += n;
    *got = n;
    return Status::Ok();
  }

 private:
  Span<const uint8_t> bytes_;
  size_t step_;
  size_t at_ = 0;
};

template <typename Runner>
void StreamChunks(Runner& runner, Span<const uint8_t> link_bytes, size_t step) {
  static uint8_t buffer[1024];
  BytesLink link(link_bytes, step);
  glidepath::ChunkStream stream(Span<uint8_t>(buffer, sizeof(buffer)), link);
  glidepath::PlanError error;
  // The link never waits (it ends instead), so kUnavailable is not a documented answer here.
  const Status loaded = runner.LoadStream(stream, &error);
  if (!loaded.ok()) {
    if (!Documented(loaded, {Status::CorruptData(), Status::Full(), Status::InvalidArgument(),
                             Status::Overflow(), Status::OutOfRange()})) {
      Finding(std::string("LoadStream returned an undocumented status: ") + loaded.name());
    }
    if (error.field == glidepath::PlanField::kChunk &&
        stream.fault() == glidepath::ChunkFault::kNone) {
      Finding("a chunk error without the chunk fault");
    }
    return;
  }
  AxisSetpoint out[glidepath::kMaxPlanAxes];
  const uint32_t axes = runner.axis_count();
  for (uint64_t t = 0; t <= kMaxTicks; ++t) {
    const Status filled = runner.Fill();
    if (filled == Status::Unavailable()) Finding("a link that has ended reported as late");
    const glidepath::TickInfo info = runner.Tick(Span<AxisSetpoint>(out, axes));
    if (info.tick != t) Finding("ticks out of order");
    if (t >= runner.last_tick()) break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const bool reseal = (data[0] & 1u) == 0;
  std::vector<uint8_t> blob(data + 1, data + size);
  if (reseal && blob.size() >= 4) {
    const size_t n = blob.size() - 4;
    const uint32_t crc = glidepath::Crc32::Of(Span<const uint8_t>(blob.data(), n));
    for (size_t i = 0; i < 4; ++i) blob[n + i] = static_cast<uint8_t>(crc >> (8 * i));
  }
  const Span<const uint8_t> bytes(blob.data(), blob.size());
  // Host-like capacities, and the smallest firmware build (most plans: kFull).
  static auto* host = new glidepath::PlanRunner<8, 16>();
  static auto* firmware = new glidepath::PlanRunner<2, 4>();
  LoadAndStream(*host, bytes);
  LoadAndStream(*firmware, bytes);
  StreamChunks(*firmware, Span<const uint8_t>(data + 1, size - 1), 1 + (data[0] >> 1) % 64);
  return 0;
}
