// The scenario's timing rule: how seconds become whole ticks for moves, dwells and pulses.
#pragma once

#include <cstdint>
#include <string>

namespace glidepath::host {

// The most ticks one move or one dwell may last (the plan stores them as uint32).
inline constexpr uint64_t kMaxTicksPerPart = 0x7FFFFFFFu;

// Whether a move's duration was given by the user or computed from limits (trapezoid, scurve).
enum class DurationKind { kGiven, kComputed };

// A move of duration T lasts K = max(1, round(T * tick_hz)) ticks, or K = max(1, ceil(T * tick_hz))
// when T was computed, so that the limits it was computed from still hold. Throws InputError
// (file, pointer) for a duration that is not finite and positive or too long.
uint32_t MoveTicks(double duration_s, uint32_t tick_hz, DurationKind kind, const std::string& file,
                   const std::string& pointer);

// A dwell of D = round(dwell_s * tick_hz) ticks (0 allowed). Throws InputError when too long.
uint32_t DwellTicks(double dwell_s, uint32_t tick_hz, const std::string& file, const std::string& pointer);

// A trigger pulse of round(pulse_s * tick_hz) ticks, at least 1 for any pulse_s > 0; 0 for 0.
uint32_t PulseTicks(double pulse_s, uint32_t tick_hz, const std::string& file, const std::string& pointer);

}  // namespace glidepath::host
