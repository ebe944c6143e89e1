// OutputDir: files written under unique temporary names in a locked directory and renamed into
// place together at the end, so that a failed run leaves no partial file and no half-new set.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace glidepath::host {

// Collects the outputs of one command in DIR.
//
// - DIR is locked for the object's lifetime (flock on "DIR/.glidepath.lock"): a second run
//   into a busy DIR is refused with InputError. Holding the lock also proves that temporaries
//   left in DIR (".NAME.partial.XXXXXX", ".NAME.backup.XXXXXX") belong to a run that died (a
//   kernel drops the lock of a dead process), so the constructor removes them.
// - Each file is written to a temporary made by mkstemp in DIR (unique per process), through a
//   stream that records the first write error (errno) of its file.
// - Commit() checks every file's writes and every target (none may be a directory) before it
//   renames any; if a rename still fails part-way, the targets already replaced are rolled back
//   to what they were (kept as hard-linked backups until the commit is through).
// - If Commit() is never reached (an exception, an error, a signal that ends the run), the
//   destructor deletes the temporaries, and DIR itself if this object created it.
// Throws InputError(PATH, "", "...: strerror") for a DIR that cannot be created or locked, a
// busy DIR, and a file that cannot be written or renamed, naming the file that failed.
class OutputDir {
 public:
  explicit OutputDir(std::string dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // A stream for NAME (a plain file name). Stays valid until Commit() or destruction.
  std::ostream& Open(const std::string& name);
  // Writes `bytes` over NAME's temporary at `offset` (a header patched once its totals are
  // known). Throws InputError for a write that fails.
  void RewriteAt(const std::string& name, uint64_t offset, const std::vector<uint8_t>& bytes);
  // Calls `chunk` with what NAME's temporary holds so far, in order, a buffer at a time (a file
  // made from another: plan.h from plan.bin). Throws InputError for a write or read that failed.
  void ReadBack(const std::string& name, const std::function<void(const uint8_t*, std::size_t)>& chunk);
  // Writes NAME in one go.
  void WriteFile(const std::string& name, const std::string& content);
  // Flushes and closes every file, checks them and their targets, then renames each into place.
  void Commit();

  const std::string& dir() const { return dir_; }
  // The final path of NAME, for messages.
  std::string PathOf(const std::string& name) const;

  // The lock file's name inside DIR.
  static constexpr const char* kLockName = ".glidepath.lock";

 private:
  class File;
  File& Find(const std::string& name) const;

  void Lock();
  void RemoveStaleTemporaries() const;
  void ThrowIfAnyFailed() const;
  void CheckTargets() const;
  void RenameAll();

  std::string dir_;
  bool created_dir_ = false;
  bool committed_ = false;
  int lock_fd_ = -1;
  std::vector<std::unique_ptr<File>> files_;
};

}  // namespace glidepath::host
