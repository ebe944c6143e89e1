// OutputDir: a locked directory, mkstemp temporaries written through a checked buffer, and a
// commit that checks everything first and rolls back a failure part-way.
#include "glidepath/host/output/output_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <system_error>

#include "glidepath/common/input_error.h"

namespace glidepath::host {

namespace fs = std::filesystem;

namespace {

std::string Reason(int error) { return std::strerror(error); }

// A stream buffer over a file descriptor that keeps the first write error's errno, so that the
// message can name the real cause (ENOSPC, EIO, ...) of the file that failed.
class CheckedFileBuf final : public std::streambuf {
 public:
  explicit CheckedFileBuf(int fd) : fd_(fd), buffer_(1 << 16) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  int error() const { return error_; }

  // Writes `size` bytes over the file at `offset` (after what is buffered has gone out).
  bool WriteAt(off_t offset, const char* data, std::size_t size) {
    return Drain() && WriteAll(data, size, offset);
  }

 protected:
  int_type overflow(int_type c) override {
    if (!Drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n > epptr() - pptr()) {  // large writes go straight through
      if (!Drain() || !WriteAll(s, static_cast<std::size_t>(n))) return 0;
      return n;
    }
    std::memcpy(pptr(), s, static_cast<std::size_t>(n));
    pbump(static_cast<int>(n));
    return n;
  }
  int sync() override { return Drain() ? 0 : -1; }

 private:
  bool Drain() {
    const bool ok = WriteAll(pbase(), static_cast<std::size_t>(pptr() - pbase()));
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return ok;
  }
  // Writes every byte, at `offset` when it is given (pwrite), else at the file's position.
  bool WriteAll(const char* data, std::size_t size, off_t offset = -1) {
    if (error_ != 0) return false;
    while (size > 0) {
      const ssize_t n = offset < 0 ? ::write(fd_, data, size) : ::pwrite(fd_, data, size, offset);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error_ = n < 0 ? errno : EIO;
        return false;
      }
      data += n;
      size -= static_cast<std::size_t>(n);
      if (offset >= 0) offset += n;
    }
    return true;
  }

  int fd_;
  int error_ = 0;
  std::vector<char> buffer_;
};

// The mode a plain open(2) would give a new file (0666 less the umask), read without changing it
// for good.
mode_t NewFileMode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

bool IsTemporaryName(const std::string& name) {
  return name.size() > 1 && name[0] == '.' &&
         (name.find(".partial.") != std::string::npos || name.find(".backup.") != std::string::npos ||
          (name.size() > 8 && name.compare(name.size() - 8, 8, ".partial") == 0));
}

}  // namespace

class OutputDir::File {
 public:
  File(std::string name, std::string final_path, const std::string& dir) : name_(std::move(name)), final_(std::move(final_path)) {
    std::string pattern = (fs::path(dir) / ("." + name_ + ".partial.XXXXXX")).string();
    fd_ = ::mkstemp(pattern.data());
    if (fd_ < 0) throw InputError(final_, "", "cannot create a temporary file: " + Reason(errno));
    temporary_ = pattern;
    ::fchmod(fd_, NewFileMode());
    buf_ = std::make_unique<CheckedFileBuf>(fd_);
    stream_ = std::make_unique<std::ostream>(buf_.get());
  }
  ~File() {
    Close();
    std::error_code ignored;
    if (!renamed_) fs::remove(temporary_, ignored);
    if (!backup_.empty()) fs::remove(backup_, ignored);
  }

  std::ostream& stream() { return *stream_; }
  const std::string& final_path() const { return final_; }
  const std::string& name() const { return name_; }

  void RewriteAt(uint64_t offset, const uint8_t* data, std::size_t size) {
    stream_->flush();
    if (!buf_->WriteAt(static_cast<off_t>(offset), reinterpret_cast<const char*>(data), size)) {
      throw InputError(final_, "", "cannot write: " + Reason(buf_->error()));
    }
  }

  // Calls `chunk` with the file's bytes so far, in order, a buffer at a time.
  void ReadBack(const std::function<void(const uint8_t*, std::size_t)>& chunk) {
    stream_->flush();
    if (buf_->error() != 0) throw InputError(final_, "", "cannot write: " + Reason(buf_->error()));
    std::vector<uint8_t> buffer(1 << 16);
    for (off_t offset = 0;;) {
      const ssize_t n = ::pread(fd_, buffer.data(), buffer.size(), offset);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(final_, "", "cannot read back: " + Reason(errno));
      if (n == 0) return;
      chunk(buffer.data(), static_cast<std::size_t>(n));
      offset += n;
    }
  }

  // The first write error of this file as a message, or "" when every write went through.
  std::string Failure() {
    stream_->flush();
    if (buf_->error() != 0) return "cannot write: " + Reason(buf_->error());
    if (!*stream_) return "cannot write";
    return "";
  }
  // Flushes and closes; a close error (NFS, quotas) is a write error too.
  std::string CloseChecked() {
    std::string failure = Failure();
    if (fd_ >= 0 && ::close(fd_) != 0 && failure.empty()) failure = "cannot write: " + Reason(errno);
    fd_ = -1;
    return failure;
  }
  // Keeps an existing target as a hard-linked backup (under a name mkstemp reserved; DIR's lock
  // keeps anyone else from taking it back), then renames the temporary over the target.
  void RenameIntoPlace(const std::string& dir) {
    struct stat info {};
    if (::lstat(final_.c_str(), &info) == 0) {
      std::string pattern = (fs::path(dir) / ("." + name_ + ".backup.XXXXXX")).string();
      const int fd = ::mkstemp(pattern.data());
      if (fd >= 0) {
        ::close(fd);
        ::unlink(pattern.c_str());
        // Without hard links (some file systems) only this file's rollback is lost.
        if (::link(final_.c_str(), pattern.c_str()) == 0) backup_ = pattern;
      }
    }
    if (::rename(temporary_.c_str(), final_.c_str()) != 0) {
      throw InputError(final_, "", "cannot rename into place: " + Reason(errno));
    }
    renamed_ = true;
  }
  // Puts back what the target was before RenameIntoPlace (best effort: called on a failure).
  void RollBack() {
    if (!renamed_) return;
    if (!backup_.empty()) {
      ::rename(backup_.c_str(), final_.c_str());
      backup_.clear();
    } else {
      ::unlink(final_.c_str());
    }
    renamed_ = false;
  }
  // The commit went through: the backup is no longer needed.
  void Keep() {
    if (!backup_.empty()) ::unlink(backup_.c_str());
    backup_.clear();
  }

 private:
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  std::string name_, final_, temporary_, backup_;
  int fd_ = -1;
  bool renamed_ = false;
  std::unique_ptr<CheckedFileBuf> buf_;
  std::unique_ptr<std::ostream> stream_;
};

OutputDir::OutputDir(std::string dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw InputError("-o", "", "the output directory name is empty");
  std::error_code error;
  if (fs::exists(dir_, error)) {
    if (!fs::is_directory(dir_, error)) throw InputError(dir_, "", "exists and is not a directory");
  } else {
    // Remember that we made it, so that a failure can take it away again.
    created_dir_ = fs::create_directories(dir_, error);
    if (error) throw InputError(dir_, "", "cannot create directory: " + error.message());
  }
  try {
    Lock();
  } catch (...) {
    if (created_dir_) fs::remove(dir_, error);
    throw;
  }
  RemoveStaleTemporaries();
}

OutputDir::~OutputDir() {
  std::error_code error;
  files_.clear();  // removes every temporary not renamed, and every backup
  if (lock_fd_ >= 0) {
    // Unlinked while still held, so that no other run can lock this inode once we let go
    // (Lock() checks that the file it locked is still the one DIR names).
    ::unlink(PathOf(kLockName).c_str());
    ::close(lock_fd_);
  }
  if (!committed_ && created_dir_ && fs::is_empty(dir_, error)) fs::remove(dir_, error);
}

void OutputDir::Lock() {
  const std::string path = PathOf(kLockName);
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (fd < 0) throw InputError(dir_, "", "cannot create the lock file " + path + ": " + Reason(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int lock_error = errno;
      ::close(fd);
      if (lock_error == EWOULDBLOCK) {
        throw InputError(dir_, "", "is in use by another glidepath run (it holds " + path + "); use another -o directory");
      }
      throw InputError(dir_, "", "cannot lock " + path + ": " + Reason(lock_error));
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      lock_fd_ = fd;
      return;
    }
    ::close(fd);  // the run that held it removed it as we locked it: try the new one
  }
  throw InputError(dir_, "", "cannot lock " + path + ": it keeps being replaced");
}

void OutputDir::RemoveStaleTemporaries() const {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_, error)) {
    const std::string name = entry.path().filename().string();
    if (IsTemporaryName(name) && entry.is_regular_file(error)) fs::remove(entry.path(), error);
  }
}

std::string OutputDir::PathOf(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::ostream& OutputDir::Open(const std::string& name) {
  files_.push_back(std::make_unique<File>(name, PathOf(name), dir_));
  return files_.back()->stream();
}

OutputDir::File& OutputDir::Find(const std::string& name) const {
  for (const std::unique_ptr<File>& file : files_) {
    if (file->name() == name) return *file;
  }
  throw std::logic_error("OutputDir: " + name + " was not opened");
}

void OutputDir::RewriteAt(const std::string& name, uint64_t offset, const std::vector<uint8_t>& bytes) {
  Find(name).RewriteAt(offset, bytes.data(), bytes.size());
}

void OutputDir::ReadBack(const std::string& name, const std::function<void(const uint8_t*, std::size_t)>& chunk) {
  Find(name).ReadBack(chunk);
}

void OutputDir::WriteFile(const std::string& name, const std::string& content) {
  std::ostream& out = Open(name);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  ThrowIfAnyFailed();
}

void OutputDir::ThrowIfAnyFailed() const {
  for (const std::unique_ptr<File>& file : files_) {
    const std::string failure = file->Failure();
    if (!failure.empty()) throw InputError(file->final_path(), "", failure);
  }
}

void OutputDir::CheckTargets() const {
  for (const std::unique_ptr<File>& file : files_) {
    std::error_code error;
    const fs::file_status status = fs::symlink_status(file->final_path(), error);
    if (fs::is_directory(status)) {
      throw InputError(file->final_path(), "", "is a directory, so it cannot be replaced; nothing was written");
    }
  }
}

void OutputDir::RenameAll() {
  std::size_t renamed = 0;
  try {
    for (; renamed < files_.size(); ++renamed) files_[renamed]->RenameIntoPlace(dir_);
  } catch (...) {
    for (std::size_t i = renamed; i-- > 0;) files_[i]->RollBack();
    throw;
  }
  for (const std::unique_ptr<File>& file : files_) file->Keep();
}

void OutputDir::Commit() {
  for (const std::unique_ptr<File>& file : files_) {
    const std::string failure = file->CloseChecked();
    if (!failure.empty()) throw InputError(file->final_path(), "", failure);
  }
  CheckTargets();
  RenameAll();
  committed_ = true;
}

}  // namespace glidepath::host
