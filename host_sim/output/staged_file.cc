// StagedFile: temporary name, explicit commit by rename, removal on the way out otherwise.
#include "glidepath/host/output/staged_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace glidepath::host {

namespace {
std::runtime_error IoError(const std::string& path, const char* what) {
  return std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
}
}  // namespace

StagedFile::StagedFile(const std::string& dir, const std::string& name)
    : final_path_(dir + "/" + name),
      temp_path_(dir + "/." + name + ".tmp-" + std::to_string(static_cast<long>(getpid()))) {
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr) throw IoError(temp_path_, "cannot create");
}

StagedFile::~StagedFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(temp_path_.c_str());
  }
}

void StagedFile::Write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw IoError(temp_path_, "cannot write");
  }
}

void StagedFile::Commit() {
  const bool written = std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!written || !closed) {
    std::remove(temp_path_.c_str());
    throw IoError(temp_path_, "cannot write");
  }
  if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
    std::remove(temp_path_.c_str());
    throw IoError(final_path_, "cannot rename into place");
  }
}

}  // namespace glidepath::host
