// The reports behind `glidepath length` and `glidepath compare`, as library functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glidepath/host/arclength/methods.h"
#include "glidepath/host/geometry/path.h"

namespace glidepath::host {

// {"moves": [{"length": L, "pieces": [l0, l1, ...]}, ...], "total": T}, user units, by adaptive
// Gauss (the default method). Numbers are doubles, which nlohmann::json dumps with 17
// significant digits (round trip), beyond the 12 the CLI promises.
nlohmann::json LengthReport(const std::vector<Path>& moves);

struct CompareOptions {
  // Per axis, for the compact fixed-point table (every move must have this many axes).
  std::vector<double> counts_per_unit;
  double tolerance_counts = 0.25;
  int forward_differencing_steps = 256;
  SubdivisionOptions subdivision;
  UniformGaussOptions uniform_gauss;
  AdaptiveGaussOptions adaptive_gauss;
  double qags_relative_tolerance = 1e-13;
};

// One method's row, summed over the moves.
struct CompareRow {
  std::string method;      // "forward differencing", "subdivision", "uniform Gauss", "adaptive Gauss",
                           // "compact fixed-point table"
  std::string parameters;  // e.g. "256 steps per piece"
  std::int64_t evaluations = 0;
  double length = 0.0;
  double relative_error = 0.0;  // (length - reference) / reference; for the compact table see below
  double seconds = 0.0;         // mean wall time of one run over all moves (informative only)
};

// The compact table's row: at run time it evaluates neither C nor |C'| (evaluations 0): the core
// reads u(s) from the table in integer arithmetic. Its length is the adaptive-Gauss length it is
// normalized by; its relative_error is the largest |LENGTH(0, u(s)) - s L| / L over 4,096
// uniform s per move (how far along the path the table's u lands); seconds is its build time,
// verification included; and it reports its size and its verified position error.
struct CompactSummary {
  std::size_t entries = 0;
  std::size_t spans = 0;
  double max_position_error_counts = 0.0;
};

struct CompareReport {
  double reference_length = 0.0;  // GSL QAGS
  std::int64_t reference_evaluations = 0;
  double reference_relative_tolerance = 0.0;
  std::vector<CompareRow> rows;   // the five methods in the order above
  CompactSummary compact;
  double tolerance_counts = 0.0;
};

// Runs every method on every move. Throws std::invalid_argument when counts_per_unit does not
// match a move's axes (and what ToCoreCurve / BuildCompactArcTable throw).
CompareReport RunCompare(const std::vector<Path>& moves, const CompareOptions& options);

// {"reference": {...}, "methods": [{"method", "parameters", "evaluations", "length",
// "relative_error", "seconds"}, ...], "compact_table": {"entries", "spans",
// "max_position_error_counts", "tolerance_counts"}}
nlohmann::json CompareReportJson(const CompareReport& report);

// The same as an aligned text table, one row per method, the reference last.
std::string CompareReportText(const CompareReport& report);

}  // namespace glidepath::host
