// PlanTempFile and PlanFileSource: plan.bin on a temporary, written and then run.
#include "plan_temp_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "glidepath/common/input_error.h"

namespace glidepath::host::cli {

namespace {

// The bytes read from the file at a time, at least.
constexpr size_t kReadBytes = size_t{1} << 16;

}  // namespace

PlanTempFile::PlanTempFile(std::string name) : name_(std::move(name)), file_(std::tmpfile()) {
  if (file_ == nullptr) Fail("cannot make a temporary file");
}

PlanTempFile::~PlanTempFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void PlanTempFile::Fail(const char* what) const {
  throw InputError(name_, "", std::string(what) + ": " + std::strerror(errno));
}

void PlanTempFile::Append(const uint8_t* data, std::size_t size) {
  if (std::fwrite(data, 1, size, file_) != size) Fail("cannot write a temporary file");
  size_ += size;
}

void PlanTempFile::RewriteHeader(const std::vector<uint8_t>& header) {
  // Back to the end afterwards: Append writes where the file position is.
  if (std::fseek(file_, 0, SEEK_SET) != 0 ||
      std::fwrite(header.data(), 1, header.size(), file_) != header.size() ||
      std::fseek(file_, 0, SEEK_END) != 0 || std::fflush(file_) != 0) {
    Fail("cannot write a temporary file");
  }
}

void PlanTempFile::CopyTo(std::ostream& out) {
  if (std::fflush(file_) != 0 || std::fseek(file_, 0, SEEK_SET) != 0)
    Fail("cannot read a temporary file");
  std::vector<char> buffer(kReadBytes);
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), file_)) > 0;) {
    out.write(buffer.data(), static_cast<std::streamsize>(n));
  }
  if (std::ferror(file_) != 0) Fail("cannot read a temporary file");
}

PlanFileSource::PlanFileSource(const PlanTempFile& plan) : plan_(plan) {
  if (std::fflush(plan.file()) != 0 || std::fseek(plan.file(), 0, SEEK_SET) != 0) {
    throw InputError(plan.name(), "",
                     std::string("cannot read a temporary file: ") + std::strerror(errno));
  }
}

Status PlanFileSource::Require(size_t offset, size_t count) {
  if (offset < base_) return Status::InvalidArgument();
  if (offset + count <= base_ + window_.size()) return Status::Ok();
  if (failed_) return Status::CorruptData();
  // Only now may the window's bytes move: the reader has released the move before.
  window_.erase(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(released_ - base_));
  base_ = released_;
  const size_t wanted = std::max(offset + count - (base_ + window_.size()), kReadBytes);
  const size_t have = window_.size();
  window_.resize(have + wanted);
  const size_t got = std::fread(window_.data() + have, 1, wanted, plan_.file());
  window_.resize(have + got);
  crc_.Update(Span<const uint8_t>(window_.data() + have, got));
  read_ += got;
  if (offset + count <= base_ + window_.size()) return Status::Ok();
  failed_ = true;  // the plan ends early (the file was cut, or cannot be read)
  return Status::CorruptData();
}

bool PlanFileSource::EndsIntactAt(size_t total_bytes) const {
  return !failed_ && read_ == total_bytes && plan_.size() == total_bytes &&
         crc_.Value() == kCrc32Residue;
}

}  // namespace glidepath::host::cli
