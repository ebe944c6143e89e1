// report.json and summary.json: what `glidepath plan` and `glidepath sim` say about a program.
#pragma once

#include <nlohmann/json.hpp>

#include "glidepath/host/planner/program.h"

namespace glidepath::host {

// report.json: the plan's sizes; per move its timing, length, curve pieces, profile, segment
// runs and its compact table (sizes, verified error and every entry as [s, piece, u, du/ds]);
// the certified bound and the maximum deviation reached; the planner's notes.
nlohmann::json PlanReportJson(const Program& program);

// summary.json: ticks, duration_s, max_deviation_counts, stream_fnv1a64, and per axis
// max_velocity and max_acceleration in its units (from the reference at the ticks, velocity steps
// counted over one tick); also the tick rate, the bound and the notes.
nlohmann::json SimSummaryJson(const Program& program);

}  // namespace glidepath::host
