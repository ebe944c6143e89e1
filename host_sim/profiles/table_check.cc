// Table profile rules: monotone, from (0, 0) to (1, 1), points far enough apart for the core.
#include "glidepath/host/profiles/table_check.h"

#include <cmath>
#include <string>

#include "glidepath/common/message_text.h"

namespace glidepath::host {

namespace {
std::string Describe(size_t i, const TablePoint& p) {
  return "point " + std::to_string(i) + " (tau " + MessageNumber(p.tau) + ", s " + MessageNumber(p.s) + ")";
}
}  // namespace

std::optional<TableProblem> FindTableProblem(const std::vector<TablePoint>& points) {
  if (points.size() < 2) {
    return TableProblem{std::nullopt, "a table needs at least 2 points, from [0, 0] to [1, 1]"};
  }
  if (points.size() > kMaxTablePoints) {
    return TableProblem{std::nullopt, "a table holds at most " + std::to_string(kMaxTablePoints) +
                                          " points, not " + std::to_string(points.size())};
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const TablePoint& p = points[i];
    if (!std::isfinite(p.tau) || !std::isfinite(p.s)) {
      return TableProblem{i, "point " + std::to_string(i) + " is not finite"};
    }
    if (i == 0) {
      if (p.tau != 0 || p.s != 0)
        return TableProblem{i, Describe(i, p) + ": the first point must be [0, 0]"};
      continue;
    }
    const TablePoint& prev = points[i - 1];
    if (!(p.tau > prev.tau)) {
      return TableProblem{i, Describe(i, p) + ": tau must increase, and it does not after " +
                                 Describe(i - 1, prev)};
    }
    if (p.tau - prev.tau < kMinTableStep) {
      return TableProblem{
          i, Describe(i, p) + ": tau must advance by at least 2^-24 from " + Describe(i - 1, prev)};
    }
    if (p.s < prev.s) {
      return TableProblem{i, Describe(i, p) + ": s decreases after " + Describe(i - 1, prev) +
                                 "; a distance-time table must be non-decreasing"};
    }
    if (p.tau > 1 || p.s > 1) {
      return TableProblem{i, Describe(i, p) + ": tau and s must stay within [0, 1]"};
    }
  }
  const TablePoint& last = points.back();
  if (last.tau != 1 || last.s != 1) {
    return TableProblem{points.size() - 1,
                        Describe(points.size() - 1, last) + ": the last point must be [1, 1]"};
  }
  return std::nullopt;
}

}  // namespace glidepath::host
