// report.json and summary.json: what `glidepath plan` and `glidepath sim` say about a program.
#pragma once

#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "glidepath/host/planner/program.h"

namespace glidepath::host {

// report.json: the plan's sizes; per move its timing, length, curve pieces, profile, segment
// runs and its compact table (sizes, verified error and every entry as [s, piece, u, du/ds]);
// the certified bound and the maximum deviation reached; the planner's notes.
nlohmann::json PlanReportJson(const Program& program);
// Its row for one move.
nlohmann::json MoveReportJson(const Program& program, const PlannedMove& move);

// report.json for a program whose moves are not held (PlanOptions::keep_moves false): each
// move's row goes to an anonymous temporary file (std::tmpfile, gone with the process however it
// ends) as it is planned, and Write puts the report together around them, the same text as
// PlanReportJson(program).dump(2) + "\n" would be with the moves held. Throws InputError
// ("report.json") when the temporary file cannot be made, written or read.
class PlanReportRows {
 public:
  PlanReportRows();
  ~PlanReportRows();
  PlanReportRows(const PlanReportRows&) = delete;
  PlanReportRows& operator=(const PlanReportRows&) = delete;

  void Add(const Program& program, const PlannedMove& move);
  void Write(std::ostream& out, const Program& program);

 private:
  std::FILE* rows_;
  std::size_t count_ = 0;
};

// summary.json: ticks, duration_s, max_deviation_counts, stream_fnv1a64, and per axis
// max_velocity and max_acceleration in its units (from the reference at the ticks, velocity steps
// counted over one tick); also the tick rate, the bound and the notes.
nlohmann::json SimSummaryJson(const Program& program);

}  // namespace glidepath::host
