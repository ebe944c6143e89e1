// The host's conversion of a path and its arc-length table into the core's plan records.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "glidepath/arclength/arc_table_pods.h"
#include "glidepath/curve/curve_pods.h"
#include "glidepath/host/arclength/arc_length_table.h"
#include "glidepath/host/geometry/path.h"

namespace glidepath::host {

// A move's curve as the core holds it: coefficients in counts (Q40.24), piece-major.
struct CoreCurve {
  CurveDesc desc{};
  std::vector<CurveCoeffs> coeffs;
};

// Scales every piece by counts_per_unit (one per axis, > 0) and rounds to Q40.24. Each piece's
// cubic coefficient absorbs the rounding of the others so that it ends exactly where the next
// one starts: the core's pieces meet bit for bit. Throws std::invalid_argument for a bad
// counts_per_unit, std::range_error (naming piece and axis) when a coefficient exceeds 2^35
// counts or a piece leaves the int32 count range.
CoreCurve ToCoreCurve(const Path& path, const std::vector<double>& counts_per_unit);

struct CompactTableOptions {
  // The largest position error allowed on any axis, in counts, between the core's
  // C(u(s)) (table, then curve, both fixed point) and the exact C(u(s)).
  double tolerance_counts = 0.25;
  // Samples per interval in the verification (and at every entry).
  int samples_per_interval = 16;
  // A span that needs more intervals than this is halved instead.
  std::uint32_t max_intervals_per_span = 64;
  // The work bound: samples evaluated (searches included) per span that the pieces and speed
  // minima start with. A curve that needs more (a cusp too sharp for the core's resolution,
  // which would halve its spans for minutes) is refused with std::runtime_error.
  std::size_t sample_budget_per_span = std::size_t{1} << 18;
};

// The compact table of one move, with the figures its builder verified.
struct CompactArcTable {
  std::vector<ArcTableSpanDesc> spans;
  std::vector<ArcTableEntry> entries;
  double max_error_counts = 0.0;  // over every sample of the accepted spans, every axis
  std::size_t samples = 0;        // how many samples that maximum is over
};

// Builds the smallest table this method finds that meets the tolerance. Spans start at every
// piece junction and every interior speed minimum (see arc_table_pods.h for why); in each span
// the entry count is the smallest that meets 95 % of options.tolerance_counts on dense samples
// (16 per interval and every entry; the 5 % covers peaks between samples), searched on 4 samples
// per interval by prediction from the Hermite error's N^-4 decay and then bisection; a
// span that needs more than max_intervals_per_span (or whose error stops falling like N^-4) is
// halved in s and each half fitted alone (near a zero of the speed, where u(s) behaves like a square root, this grades the spans
// geometrically). Every sample compares the core's own lookup and curve evaluation (the same
// integer code the firmware runs) with the path evaluated at the exact u(s) from `table`.
// Entry slopes are du/ds = L / |C'(u)|, limited to 3 times the secant of each neighbouring
// interval (the Fritsch-Carlson bound, which keeps every interval monotone, and the only value
// possible where |C'| = 0). Throws std::runtime_error when a span of one raw step of s still
// misses the tolerance (u's 2^-30 resolution on an extremely fast piece), or when the samples
// exceed options.sample_budget_per_span times the starting spans (so a hopeless curve is refused
// in seconds, the same way on every machine).
CompactArcTable BuildCompactArcTable(const ArcLengthTable& table, const CoreCurve& curve,
                                     const std::vector<double>& counts_per_unit,
                                     const CompactTableOptions& options = {});

}  // namespace glidepath::host
