// OutputDir: files written under temporary names and renamed at the end, so that a failed run
// leaves no partial file behind.
#pragma once

#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace glidepath::host {

// Collects the outputs of one command in DIR. Each file is written to "DIR/.NAME.partial" and
// renamed to "DIR/NAME" by Commit(). If Commit() is never reached (an exception, an error),
// the destructor deletes the partial files, and DIR itself if this object created it and it is
// empty. Throws InputError(DIR, "", ...) when DIR cannot be created or a file cannot be written.
class OutputDir {
 public:
  explicit OutputDir(std::string dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // A stream for NAME (a plain file name). Stays valid until Commit() or destruction.
  std::ofstream& Open(const std::string& name);
  // Writes NAME in one go.
  void WriteFile(const std::string& name, const std::string& content);
  // Flushes and closes every file, then renames each into place.
  void Commit();

  const std::string& dir() const { return dir_; }
  // The final path of NAME, for messages.
  std::string PathOf(const std::string& name) const;

 private:
  struct File {
    std::string name;
    std::string partial_path;
    std::unique_ptr<std::ofstream> stream;
  };

  std::string dir_;
  bool created_dir_ = false;
  bool committed_ = false;
  std::vector<File> files_;
};

}  // namespace glidepath::host
