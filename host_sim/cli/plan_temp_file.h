// plan.bin on an anonymous temporary file: written as the planner makes it, then run from the file.
#pragma once

#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/plan/crc32.h"
#include "glidepath/plan/plan_source.h"

namespace glidepath::host::cli {

// The plan's bytes on std::tmpfile (gone with the process however it ends), so that `sim` and
// `run` hold no more of a plan than the move running. Throws InputError naming `file` when the
// temporary cannot be made, written or read.
class PlanTempFile final : public PlanBytesSink {
 public:
  explicit PlanTempFile(std::string file);
  ~PlanTempFile() override;
  PlanTempFile(const PlanTempFile&) = delete;
  PlanTempFile& operator=(const PlanTempFile&) = delete;

  void Append(const uint8_t* data, std::size_t size) override;
  void RewriteHeader(const std::vector<uint8_t>& header) override;
  // The whole plan, copied to `out` (plan.bin in an output directory).
  void CopyTo(std::ostream& out);
  std::FILE* file() const { return file_; }
  uint64_t size() const { return size_; }
  const std::string& name() const { return name_; }

 private:
  [[noreturn]] void Fail(const char* what) const;

  std::string name_;
  std::FILE* file_;
  uint64_t size_ = 0;
};

// The finished plan of a PlanTempFile read from its start as the core's runtime asks for it
// (PlanRunner::LoadStream): a window that holds the move running and the next, its CRC-32
// checked as the bytes go by. The file must outlive the source and not be written meanwhile.
class PlanFileSource final : public PlanByteSource {
 public:
  explicit PlanFileSource(const PlanTempFile& plan);

  Status Require(size_t offset, size_t count) override;
  void Release(size_t offset) override { released_ = std::max(released_, offset); }
  Status Prefetch() override { return Status::Ok(); }
  Span<const uint8_t> window() const override {
    return Span<const uint8_t>(window_.data(), window_.size());
  }
  size_t window_offset() const override { return base_; }
  bool EndsIntactAt(size_t total_bytes) const override;
  PlanStreamKept& kept() override { return kept_; }

 private:
  const PlanTempFile& plan_;
  PlanStreamKept kept_;
  std::vector<uint8_t> window_;  // plan bytes [base_, base_ + size)
  size_t base_ = 0, released_ = 0, read_ = 0;
  Crc32 crc_;  // over the bytes read so far
  bool failed_ = false;
};

}  // namespace glidepath::host::cli
