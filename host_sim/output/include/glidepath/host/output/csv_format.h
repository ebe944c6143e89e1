// CSV number formatting by integer arithmetic: what setpoints.csv and trace.csv rows are made of.
#pragma once

#include <stdint.h>

#include <string>

namespace glidepath::host {

// Appends the decimal digits of `value` (no sign, no padding).
void AppendUnsigned(std::string& out, uint64_t value);
// Appends `value` with a '-' when negative (INT64_MIN included).
void AppendSigned(std::string& out, int64_t value);
// Appends value / scale with every decimal written ("-0.250" for -250 / 1000); `scale` is a
// power of ten from 10 up.
void AppendScaled(std::string& out, int64_t value, int64_t scale);
// Appends round(value * 1000) / 1000 with exactly three decimals ("-0.250", "12.000"), "nan"
// for a value that is not finite.
void AppendMilli(std::string& out, double value);
// Appends tick / tick_hz in seconds with six decimals: exact for every rate that divides 10^6
// and rounded to the nearest microsecond otherwise (distinct for every tick up to 1 MHz).
void AppendTickTime(std::string& out, uint64_t tick, uint32_t tick_hz);

// A CSV header cell from outside text: control characters escaped, and a cell with a comma or
// a quote quoted (RFC 4180), so that a header is always one line of the right width.
std::string CsvHeaderCell(const std::string& text);

}  // namespace glidepath::host
