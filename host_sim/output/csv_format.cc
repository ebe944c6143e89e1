// CSV number formatting: digits two at a time into a local buffer, appended once.
#include "glidepath/host/output/csv_format.h"

#include <cmath>

#include "glidepath/common/input_file.h"

namespace glidepath::host {

namespace {

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Writes the digits of `value` ending just before `end`; returns where they begin.
char* DigitsBefore(char* end, uint64_t value) {
  while (value >= 100) {
    const unsigned pair = static_cast<unsigned>(value % 100) * 2;
    value /= 100;
    *--end = kDigitPairs[pair + 1];
    *--end = kDigitPairs[pair];
  }
  if (value >= 10) {
    const unsigned pair = static_cast<unsigned>(value) * 2;
    *--end = kDigitPairs[pair + 1];
    *--end = kDigitPairs[pair];
  } else {
    *--end = static_cast<char>('0' + value);
  }
  return end;
}

uint64_t Magnitude(int64_t value) {
  return value < 0 ? static_cast<uint64_t>(-(value + 1)) + 1 : static_cast<uint64_t>(value);
}

}  // namespace

void AppendUnsigned(std::string& out, uint64_t value) {
  char text[24];
  char* const end = text + sizeof text;
  const char* begin = DigitsBefore(end, value);
  out.append(begin, static_cast<std::size_t>(end - begin));
}

void AppendSigned(std::string& out, int64_t value) {
  char text[24];
  char* const end = text + sizeof text;
  char* begin = DigitsBefore(end, Magnitude(value));
  if (value < 0) *--begin = '-';
  out.append(begin, static_cast<std::size_t>(end - begin));
}

void AppendScaled(std::string& out, int64_t value, int64_t scale) {
  const uint64_t magnitude = Magnitude(value);
  const auto unit = static_cast<uint64_t>(scale);
  char text[48];
  char* const end = text + sizeof text;
  char* begin = DigitsBefore(end, magnitude % unit + unit);  // a leading 1 keeps the zeros
  *begin = '.';                                              // ... and becomes the point
  begin = DigitsBefore(begin, magnitude / unit);
  if (value < 0) *--begin = '-';
  out.append(begin, static_cast<std::size_t>(end - begin));
}

void AppendMilli(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "nan";
    return;
  }
  AppendScaled(out, std::llround(value * 1000.0), 1000);
}

void AppendTickTime(std::string& out, uint64_t tick, uint32_t tick_hz) {
  const uint64_t micros = tick / tick_hz * 1000000 + (tick % tick_hz * 1000000 + tick_hz / 2) / tick_hz;
  AppendScaled(out, static_cast<int64_t>(micros), 1000000);
}

std::string CsvHeaderCell(const std::string& text) {
  const std::string cell = EscapeControlCharacters(text);
  if (cell.find_first_of(",\"") == std::string::npos) return cell;
  std::string quoted = "\"";
  for (const char c : cell) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace glidepath::host
