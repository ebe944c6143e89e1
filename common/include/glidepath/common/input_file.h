// ReadInputFile: every outside file (scenario, plan blob, driver map) read with a size bound,
// as bytes, from regular files only (or "-" for standard input where a command allows it).
#pragma once

#include <cstddef>
#include <string>

namespace glidepath {

// The limits of what glidepath reads. A scenario or a driver map is text a person or a tool
// wrote: 64 MiB is far beyond any real one (a move of 8192 eight-axis Bezier pieces is about
// 4 MiB). A plan blob may be as large as its format allows (its total size is a u32).
inline constexpr std::size_t kMaxTextInputBytes = std::size_t{64} << 20;
inline constexpr std::size_t kMaxPlanInputBytes = 0xffffffffu;

struct InputFileRules {
  std::size_t max_bytes = kMaxTextInputBytes;
  bool stdin_dash = false;  // "-" reads standard input (bounded the same way)
};

// The whole content of `path`, byte for byte (NULs included). Throws InputError(path, "", ...)
// for a file that does not exist or cannot be opened (with strerror), anything but a regular
// file (a directory, a FIFO, a device such as /dev/zero: refused before a byte is read, and
// without blocking on a FIFO that has no writer), and a file or stream longer than
// rules.max_bytes (a regular file by its size before a byte is read, "is N bytes, larger than the
// limit of M bytes"; standard input, or a file that grows while read, after reading at most
// max_bytes + 64 KiB).
std::string ReadInputFile(const std::string& path, const InputFileRules& rules = {});

// "line L, column C" (both from 1) of a byte offset into `text`, for messages about text.
std::string LineAndColumn(const std::string& text, std::size_t byte);

// Throws InputError(file, "", ...) naming the line and column of the first NUL byte in `text`
// (a JSON text has none; a parser reading C strings would stop there and miss the rest).
void RefuseNulBytes(const std::string& text, const std::string& file);

// `text` with control characters written as escapes (\n, \t, \xHH), so that a message built
// from outside text stays one printable line. InputError applies it to every part of what();
// every output that prints outside text (stderr lines, plot.svg, CSV headers) uses it too.
std::string EscapeControlCharacters(const std::string& text);

}  // namespace glidepath
