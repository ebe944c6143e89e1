// The rules a table profile's points must obey, shared by the scenario reader and the builder.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/host/profiles/profile_spec.h"

namespace glidepath::host {

// What is wrong with a list of table points: the first offending point (or none when the list
// as a whole is wrong, e.g. too short) and why.
struct TableProblem {
  std::optional<size_t> point;
  std::string message;
};

// The first problem, in point order: fewer than 2 or more than kMaxTablePoints points; a
// non-finite value; the first point not (0, 0) or the last not (1, 1); tau not increasing by at
// least kMinTableStep; s decreasing or outside [0, 1]. nullopt when the points are usable.
std::optional<TableProblem> FindTableProblem(const std::vector<TablePoint>& points);

}  // namespace glidepath::host
