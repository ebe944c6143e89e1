// StagedFile: an output file written under a temporary name and renamed into place when done.
#pragma once

#include <stdio.h>

#include <string>

namespace glidepath::host {

// Opens DIR/.NAME.tmp-PID for writing; Commit() flushes, closes and renames it to DIR/NAME, so
// that a reader never sees a half-written file; the destructor removes an uncommitted one.
// Throws std::runtime_error naming the path when the file cannot be opened, written or renamed.
class StagedFile {
 public:
  StagedFile(const std::string& dir, const std::string& name);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  FILE* stream() { return file_; }
  void Write(const std::string& text);
  void Commit();

  const std::string& final_path() const { return final_path_; }
  const std::string& temp_path() const { return temp_path_; }

 private:
  std::string final_path_;
  std::string temp_path_;
  FILE* file_ = nullptr;
};

}  // namespace glidepath::host
