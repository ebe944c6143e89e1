// The small helpers every reader's messages share: RFC 6901 pointer tokens, numbers that say
// what they are, and the Q32.32 scale of the core's positions.
#pragma once

#include <cstddef>
#include <string>

// Next to InputError (same library, same namespace), because every writer of an InputError
// needs them: host_sim's readers and planner as much as the drivers' map readers.
namespace glidepath {

// `pointer` extended by one reference token, escaped as RFC 6901 requires ('~' -> "~0",
// '/' -> "~1"): JsonPointerAppend("/axes", "a/b") is "/axes/a~1b".
std::string JsonPointerAppend(const std::string& pointer, const std::string& token);
std::string JsonPointerAppend(const std::string& pointer, std::size_t index);

// A number for a message: the shortest text that reads back as the same double ("0.25",
// "1e-09", "1e-320", "123456.78901234"), so a tiny or a close value is never shown as 0 or as
// its neighbour; "nan", "inf", "-inf" for the others.
std::string MessageNumber(double value);

// One in every format of the core with 32 fraction bits (Q32.32 positions, velocities and
// accelerations in counts, Q.32 du/ds), as a double: raw = value * kQ32Scale.
inline constexpr double kQ32Scale = 4294967296.0;  // 2^32

}  // namespace glidepath
