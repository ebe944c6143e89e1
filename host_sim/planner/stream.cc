// Stream: PlanRunner on the heap (its queue is large), errors named for the CLI.
#include "glidepath/host/planner/stream.h"

#include <stdexcept>

#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"

namespace glidepath::host {

std::string PlanErrorPointer(const PlanError& error) {
  switch (error.field) {
    case PlanField::kNone:
    case PlanField::kHeader:
      return "/header";
    case PlanField::kSize:
      return "/header/total_bytes";
    case PlanField::kMagic:
    case PlanField::kVersion:
    case PlanField::kTotals:
      return std::string("/header/") + PlanFieldName(error.field);
    case PlanField::kChecksum:
      return "/checksum";
    case PlanField::kChunk:
      return "/chunks";
    case PlanField::kAxis:
      return "/axes/" + std::to_string(error.index);
    case PlanField::kCapacity:
      return error.move == 0 && error.byte_offset < kPlanHeaderBytes ? "/header/capacity"
                                                                     : "/moves/" + std::to_string(error.move);
    case PlanField::kMoveRecord:
    case PlanField::kCurve:
    case PlanField::kTable:
    case PlanField::kProfile:
    case PlanField::kRuns:
    case PlanField::kJoin:
    case PlanField::kSegments:
      return "/moves/" + std::to_string(error.move) + "/" + PlanFieldName(error.field);
  }
  return "";
}

std::string PlanErrorMessage(const PlanError& error) {
  std::string what;
  switch (error.field) {
    case PlanField::kSize: what = "the blob's size does not match its header (truncated?)"; break;
    case PlanField::kMagic: what = "not a glidepath plan (bad magic)"; break;
    case PlanField::kVersion: what = "unsupported plan version"; break;
    case PlanField::kHeader: what = "invalid header field"; break;
    case PlanField::kChecksum: what = "CRC-32 mismatch: the plan is corrupt"; break;
    case PlanField::kChunk:
      what = "a chunk of the streamed plan failed its checks";
      break;
    case PlanField::kCapacity: what = "the plan has more axes than the runtime holds"; break;
    case PlanField::kAxis: what = "invalid axis record"; break;
    case PlanField::kMoveRecord: what = "invalid move record (sizes, ticks or reserved fields)"; break;
    case PlanField::kCurve: what = "invalid curve records (range, or pieces that do not meet)"; break;
    case PlanField::kTable: what = "invalid arc-length table"; break;
    case PlanField::kProfile: what = "invalid profile"; break;
    case PlanField::kRuns: what = "segment runs do not add up to the move's ticks"; break;
    case PlanField::kJoin: what = "the move does not start where the previous one ends"; break;
    case PlanField::kTotals: what = "header totals do not match the moves"; break;
    case PlanField::kSegments:
      what = "segment knot " + std::to_string(error.index) + " is beyond the format's position or velocity range";
      break;
    case PlanField::kNone: what = "invalid plan"; break;
  }
  return what + " (" + error.status.name() + ", byte " + std::to_string(error.byte_offset) + ")";
}

Stream::Stream(std::vector<uint8_t> blob, const std::string& file)
    // Default-initialized (new T, not make_unique<T>()): value-initialization would zero its
    // queue, which the planner stage fills before use anyway.
    : blob_(std::move(blob)), runner_(new HostPlanRunner) {
  PlanError error;
  const Status loaded = runner_->Load(Span<const uint8_t>(blob_.data(), blob_.size()), &error);
  if (!loaded.ok()) Refuse(loaded, error, file);
}

Stream::Stream(PlanByteSource& source, const std::string& file) : runner_(new HostPlanRunner) {
  PlanError error;
  const Status loaded = runner_->LoadStream(source, &error);
  if (!loaded.ok()) Refuse(loaded, error, file);
}

void Stream::Refuse(Status status, const PlanError& error, const std::string& file) {
  if (error.field == PlanField::kNone) throw InputError(file, "", std::string("invalid plan: ") + status.name());
  throw InputError(file, PlanErrorPointer(error), PlanErrorMessage(error));
}

Stream::~Stream() = default;

TickInfo Stream::Tick(std::vector<AxisSetpoint>& out) {
  out.resize(axis_count());
  const Status filled = runner_->Fill();
  if (!filled.ok() && filled != Status::Unavailable()) {
    throw std::runtime_error(std::string("core planner stage failed: ") + filled.name());
  }
  return runner_->Tick(Span<AxisSetpoint>(out.data(), out.size()));
}

double Stream::ExactPosition(uint32_t axis) const {
  return static_cast<double>(runner_->interpolator().position(static_cast<int>(axis)).raw()) / kQ32Scale;
}

}  // namespace glidepath::host
