// LengthReport and the compare report: every method on every move, against GSL's QAGS.
#include "glidepath/host/arclength/reports.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "glidepath/arclength/arc_table.h"
#include "glidepath/host/arclength/arc_length_table.h"
#include "glidepath/host/arclength/compact_table.h"

namespace glidepath::host {

nlohmann::json LengthReport(const std::vector<Path>& moves) {
  nlohmann::json report = {{"moves", nlohmann::json::array()}};
  double total = 0.0;
  for (const Path& path : moves) {
    nlohmann::json pieces = nlohmann::json::array();
    double length = 0.0;
    for (const CubicPiece& piece : path.pieces()) {
      const double l = AdaptiveGaussPieceLength(piece, path.axis_count(), 0.0, 1.0).length;
      pieces.push_back(l);
      length += l;
    }
    report["moves"].push_back({{"length", length}, {"pieces", pieces}});
    total += length;
  }
  report["total"] = total;
  return report;
}

namespace {

using Clock = std::chrono::steady_clock;

// The mean wall time of `run` after one warm-up call (which builds, e.g., the Gauss rules),
// repeated until 5 ms have passed (at most 1,000 times), and its last result.
ArcLengthResult Timed(const std::function<ArcLengthResult()>& run, double* seconds) {
  ArcLengthResult result = run();
  const Clock::time_point start = Clock::now();
  int runs = 0;
  double elapsed = 0.0;
  do {
    result = run();
    ++runs;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < 5e-3 && runs < 1000);
  *seconds = elapsed / runs;
  return result;
}

ArcLengthResult Sum(const std::vector<Path>& moves, const std::function<ArcLengthResult(const Path&)>& method) {
  ArcLengthResult total;
  for (const Path& path : moves) {
    const ArcLengthResult r = method(path);
    total.length += r.length;
    total.evaluations += r.evaluations;
  }
  return total;
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace

CompareReport RunCompare(const std::vector<Path>& moves, const CompareOptions& options) {
  CompareReport report;
  report.reference_relative_tolerance = options.qags_relative_tolerance;
  report.tolerance_counts = options.tolerance_counts;
  const ArcLengthResult reference =
      Sum(moves, [&](const Path& p) { return QagsLength(p, options.qags_relative_tolerance); });
  report.reference_length = reference.length;
  report.reference_evaluations = reference.evaluations;

  const auto add = [&](const std::string& method, const std::string& parameters,
                       const std::function<ArcLengthResult(const Path&)>& run) {
    CompareRow row;
    row.method = method;
    row.parameters = parameters;
    const ArcLengthResult r = Timed([&] { return Sum(moves, run); }, &row.seconds);
    row.evaluations = r.evaluations;
    row.length = r.length;
    row.relative_error = (r.length - reference.length) / reference.length;
    report.rows.push_back(row);
  };
  add("forward differencing", std::to_string(options.forward_differencing_steps) + " steps per piece",
      [&](const Path& p) { return ForwardDifferencingLength(p, options.forward_differencing_steps); });
  add("subdivision",
      "tolerance " + Format("%g", options.subdivision.tolerance) + ", min depth " +
          std::to_string(options.subdivision.min_depth),
      [&](const Path& p) { return SubdivisionLength(p, options.subdivision); });
  add("uniform Gauss",
      std::to_string(options.uniform_gauss.points) + " points, " +
          std::to_string(options.uniform_gauss.intervals_per_piece) + " interval(s) per piece",
      [&](const Path& p) { return UniformGaussLength(p, options.uniform_gauss); });
  add("adaptive Gauss",
      std::to_string(options.adaptive_gauss.points) + " points, tolerance " +
          Format("%g", options.adaptive_gauss.tolerance) + ", split at speed minima",
      [&](const Path& p) { return AdaptiveGaussLength(p, options.adaptive_gauss); });

  CompareRow compact;
  compact.method = "compact fixed-point table";
  compact.parameters = "tolerance " + Format("%g", options.tolerance_counts) + " counts, Hermite in s, Q2.30 u";
  double worst = 0.0;
  for (const Path& path : moves) {
    if (options.counts_per_unit.size() != static_cast<std::size_t>(path.axis_count())) {
      throw std::invalid_argument("compare: counts_per_unit has " + std::to_string(options.counts_per_unit.size()) +
                                  " values for a move of " + std::to_string(path.axis_count()) + " axes");
    }
    const Clock::time_point start = Clock::now();
    const ArcLengthTable table(path, options.adaptive_gauss);
    const CoreCurve curve = ToCoreCurve(path, options.counts_per_unit);
    CompactTableOptions table_options;
    table_options.tolerance_counts = options.tolerance_counts;
    const CompactArcTable built = BuildCompactArcTable(table, curve, options.counts_per_unit, table_options);
    compact.seconds += std::chrono::duration<double>(Clock::now() - start).count();
    compact.length += table.length();
    report.compact.entries += built.entries.size();
    report.compact.spans += built.spans.size();
    report.compact.max_position_error_counts = std::max(report.compact.max_position_error_counts, built.max_error_counts);
    const ArcTable core = *ArcTable::Create({built.spans.data(), built.spans.size()},
                                            {built.entries.data(), built.entries.size()}, curve.desc.piece_count);
    constexpr int kSamples = 4096;
    for (int k = 0; k <= kSamples; ++k) {
      const std::int32_t s = static_cast<std::int32_t>((static_cast<std::int64_t>(k) << 30) / kSamples);
      const ArcPoint p = *core.Lookup(UnitQ2_30::FromRaw(s));
      const double along = table.LengthTo({p.piece, p.u.raw() / 1073741824.0});
      worst = std::max(worst, std::fabs(along - s / 1073741824.0 * table.length()) / table.length());
    }
  }
  compact.relative_error = worst;
  report.rows.push_back(compact);
  return report;
}

nlohmann::json CompareReportJson(const CompareReport& report) {
  nlohmann::json methods = nlohmann::json::array();
  for (const CompareRow& row : report.rows) {
    methods.push_back({{"method", row.method},
                       {"parameters", row.parameters},
                       {"evaluations", row.evaluations},
                       {"length", row.length},
                       {"relative_error", row.relative_error},
                       {"seconds", row.seconds}});
  }
  return {{"reference",
           {{"method", "GSL QAGS"},
            {"relative_tolerance", report.reference_relative_tolerance},
            {"length", report.reference_length},
            {"evaluations", report.reference_evaluations}}},
          {"methods", methods},
          {"compact_table",
           {{"entries", report.compact.entries},
            {"spans", report.compact.spans},
            {"max_position_error_counts", report.compact.max_position_error_counts},
            {"tolerance_counts", report.tolerance_counts}}}};
}

std::string CompareReportText(const CompareReport& report) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-27s %12s %22s %12s %12s  %s\n", "method", "evaluations", "length", "rel. error",
                "time", "parameters");
  out += line;
  const auto time = [](double seconds) {
    char t[32];
    if (seconds < 1e-3) {
      std::snprintf(t, sizeof t, "%.1f us", seconds * 1e6);
    } else {
      std::snprintf(t, sizeof t, "%.2f ms", seconds * 1e3);
    }
    return std::string(t);
  };
  for (const CompareRow& row : report.rows) {
    std::snprintf(line, sizeof line, "%-27s %12lld %22.15g %12.2e %12s  %s\n", row.method.c_str(),
                  static_cast<long long>(row.evaluations), row.length, row.relative_error, time(row.seconds).c_str(),
                  row.parameters.c_str());
    out += line;
  }
  std::snprintf(line, sizeof line, "%-27s %12lld %22.15g %12s %12s  relative tolerance %g\n", "reference: GSL QAGS",
                static_cast<long long>(report.reference_evaluations), report.reference_length, "-", "-",
                report.reference_relative_tolerance);
  out += line;
  std::snprintf(line, sizeof line,
                "compact table: %zu entries in %zu spans, position error %.4f counts (tolerance %g); its rel. error "
                "is how far along the path its u lands, and its time the build\n",
                report.compact.entries, report.compact.spans, report.compact.max_position_error_counts,
                report.tolerance_counts);
  out += line;
  return out;
}

}  // namespace glidepath::host
