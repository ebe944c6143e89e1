// ReadInputFile: open without blocking, fstat, refuse what is not a regular file, read bounded.
#include "glidepath/common/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "glidepath/common/input_error.h"

namespace glidepath {

namespace {

const char* FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string TooLarge(std::size_t max_bytes) {
  return "larger than the limit of " + std::to_string(max_bytes) + " bytes";
}

// Reads fd to its end, refusing more than max_bytes. Closes nothing.
std::string ReadBounded(int fd, const std::string& path, std::size_t max_bytes) {
  std::string bytes;
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n == 0) return bytes;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, "", std::string("cannot read: ") + std::strerror(errno));
    }
    if (static_cast<std::size_t>(n) > max_bytes - bytes.size())
      throw InputError(path, "", TooLarge(max_bytes));
    bytes.append(chunk, static_cast<std::size_t>(n));
  }
}

// Closes the descriptor however the read ends.
struct FdCloser {
  int fd;
  ~FdCloser() { ::close(fd); }
};

}  // namespace

std::string ReadInputFile(const std::string& path, const InputFileRules& rules) {
  if (path == "-" && rules.stdin_dash) return ReadBounded(STDIN_FILENO, path, rules.max_bytes);
  if (path.empty()) throw InputError(path, "", "the file name is empty");
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  const FdCloser closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0)
    throw InputError(path, "", std::string("cannot stat: ") + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) {
    throw InputError(path, "",
                     std::string("is ") + FileKind(info.st_mode) + ", not a regular file");
  }
  // Refused by its size before a byte is read (a sparse 64 GiB file costs nothing to refuse).
  if (static_cast<unsigned long long>(info.st_size) > rules.max_bytes) {
    throw InputError(path, "",
                     "is " + std::to_string(info.st_size) + " bytes, " + TooLarge(rules.max_bytes));
  }
  return ReadBounded(fd, path, rules.max_bytes);  // bounded again: the file may grow meanwhile
}

std::string LineAndColumn(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

void RefuseNulBytes(const std::string& text, const std::string& file) {
  const std::size_t nul = text.find('\0');
  if (nul == std::string::npos) return;
  throw InputError(file, "",
                   "a NUL byte at " + LineAndColumn(text, nul) + " (byte " + std::to_string(nul) +
                       "): a text file has none");
}

}  // namespace glidepath
