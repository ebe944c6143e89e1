// OutputDir: partial files, renamed on commit, removed on failure.
#include "glidepath/host/output/output_dir.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "glidepath/common/input_error.h"

namespace glidepath::host {

namespace fs = std::filesystem;

OutputDir::OutputDir(std::string dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw InputError("-o", "", "the output directory name is empty");
  std::error_code error;
  if (fs::exists(dir_, error)) {
    if (!fs::is_directory(dir_, error)) throw InputError(dir_, "", "exists and is not a directory");
    return;
  }
  // Remember that we made it, so that a failure can take it away again.
  created_dir_ = fs::create_directories(dir_, error);
  if (error) throw InputError(dir_, "", "cannot create directory: " + error.message());
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code error;
  for (File& file : files_) {
    file.stream.reset();
    fs::remove(file.partial_path, error);
  }
  if (created_dir_ && fs::is_empty(dir_, error)) fs::remove(dir_, error);
}

std::string OutputDir::PathOf(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::ofstream& OutputDir::Open(const std::string& name) {
  File file;
  file.name = name;
  file.partial_path = (fs::path(dir_) / ("." + name + ".partial")).string();
  file.stream = std::make_unique<std::ofstream>(file.partial_path, std::ios::binary | std::ios::trunc);
  if (!*file.stream) throw InputError(PathOf(name), "", std::string("cannot write: ") + std::strerror(errno));
  files_.push_back(std::move(file));
  return *files_.back().stream;
}

void OutputDir::WriteFile(const std::string& name, const std::string& content) {
  std::ofstream& out = Open(name);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (!out) throw InputError(PathOf(name), "", "cannot write");
}

void OutputDir::Commit() {
  for (File& file : files_) {
    file.stream->flush();
    const bool good = static_cast<bool>(*file.stream);
    file.stream->close();
    if (!good) throw InputError(PathOf(file.name), "", "cannot write (disk full?)");
  }
  for (File& file : files_) {
    std::error_code error;
    fs::rename(file.partial_path, PathOf(file.name), error);
    if (error) throw InputError(PathOf(file.name), "", "cannot rename into place: " + error.message());
  }
  committed_ = true;
}

}  // namespace glidepath::host
