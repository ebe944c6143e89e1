// PlanReportJson and SimSummaryJson.
#include "glidepath/host/output/plan_reports.h"

#include <algorithm>

#include "glidepath/profile/profile_desc.h"
#include "glidepath/common/message_text.h"
#include "glidepath/host/shaping/shaper.h"

namespace glidepath::host {

using nlohmann::json;

namespace {

constexpr double kQ30 = 1073741824.0;

json CertificationJson(const Program& program) {
  const Certification& c = program.certification;
  return json{{"bound_counts", c.bound_counts},
              {"max_deviation_counts", c.max_deviation_counts},
              {"max_unrounded_deviation_counts", c.max_unrounded_deviation_counts},
              {"worst_tick", c.worst_tick},
              {"worst_axis", program.axes[c.worst_axis].name},
              {"ticks_checked", c.ticks}};
}

json TableJson(const PlannedMove& move) {
  json spans = json::array(), entries = json::array();
  for (const ArcTableSpanDesc& span : move.compact.spans) {
    spans.push_back({{"piece", span.piece}, {"s_begin", span.s_begin / kQ30}, {"s_end", span.s_end / kQ30},
                     {"intervals", span.interval_count}});
    for (uint32_t i = 0; i <= span.interval_count; ++i) {
      const ArcTableEntry& e = move.compact.entries[span.first_entry + i];
      const double s = (span.s_begin + (span.s_end - span.s_begin) * (static_cast<double>(i) / span.interval_count)) / kQ30;
      entries.push_back(json::array({s, span.piece, e.u / kQ30, e.du_ds / kQ32Scale}));
    }
  }
  return json{{"spans", move.compact.spans.size()},
              {"entries", move.compact.entries.size()},
              {"bytes", move.compact.spans.size() * kPlanSpanRecordBytes + move.compact.entries.size() * kPlanEntryRecordBytes},
              {"tolerance_counts", move.table_tolerance_counts},
              {"verified_max_error_counts", move.compact.max_error_counts},
              {"span_list", spans},
              {"entry_list", entries}};
}

// What bound on each axis: the reference's largest velocity, acceleration and jerk in the move.
json MoveAxesJson(const Program& program, const PlannedMove& move) {
  json axes = json::array();
  for (std::size_t a = 0; a < program.axis_count(); ++a) {
    axes.push_back({{"name", program.axes[a].name},
                    {"max_velocity", move.max_velocity.at(a)},
                    {"max_acceleration", move.max_acceleration.at(a)},
                    {"max_jerk", move.max_jerk.at(a)}});
  }
  return axes;
}

json OptimalJson(const OptimalFigures& f) {
  return json{{"closed_form", f.closed_form},
              {"grid_intervals", f.grid_intervals},
              {"grid_duration_s", f.grid_duration_s},
              {"grid_change", f.grid_change}};
}

// Per shaped axis: its shaper, the time it adds (T_n) and the peak acceleration without and with it.
json ShapingJson(const Program& program) {
  json axes = json::array();
  for (std::size_t a = 0; a < program.axis_count(); ++a) {
    const std::optional<ShaperSpec>& spec = program.axes[a].shaper;
    if (!spec) continue;
    const AxisShapingFigures& f = program.shaping.at(a);
    axes.push_back({{"name", program.axes[a].name},
                    {"shaper", {{"type", ShaperTypeName(spec->type)}, {"freq_hz", spec->freq_hz},
                                {"damping_ratio", spec->damping_ratio}}},
                    {"added_duration_s", f.added_duration_s},
                    {"peak_acceleration", f.peak_acceleration},
                    {"peak_acceleration_shaped", f.peak_acceleration_shaped}});
  }
  return axes;
}

}  // namespace

json PlanReportJson(const Program& program) {
  json moves = json::array();
  for (const PlannedMove& move : program.moves) {
    json runs = json::array();
    for (const PlanRun& run : move.runs) runs.push_back(json::array({run.segment_ticks, run.count}));
    json pieces = json::array();
    for (std::size_t p = 0; p < move.path->piece_count(); ++p) pieces.push_back(move.table->PieceLength(p));
    json entry = {{"index", move.index},
                  {"last_index", move.last_index},
                  {"start_tick", move.start_tick},
                  {"ticks", move.ticks},
                  {"duration_s", move.duration_s()},
                  {"requested_duration_s", move.requested_duration_s},
                  {"fit", move.fit},
                  {"stretched", move.stretched},
                  {"dwell_ticks", move.dwell_ticks},
                  {"trigger_ticks", move.trigger_ticks},
                  {"length", move.table->length()},
                  {"piece_lengths", pieces},
                  {"curve_pieces", move.curve.desc.piece_count},
                  {"profile", {{"type", ProfileName(move)}, {"pieces", move.profile_pieces.pieces.size()}}},
                  {"segments", move.segments},
                  {"segment_runs", runs},
                  {"table", TableJson(move)},
                  {"max_deviation_counts", move.max_deviation_counts},
                  {"max_unrounded_deviation_counts", move.max_unrounded_deviation_counts},
                  {"axes", MoveAxesJson(program, move)}};
    if (move.optimal) entry["optimal"] = OptimalJson(*move.optimal);
    moves.push_back(std::move(entry));
  }
  json axes = json::array();
  for (const AxisSpec& axis : program.axes) {
    axes.push_back({{"name", axis.name}, {"unit", axis.unit}, {"counts_per_unit", axis.counts_per_unit}});
  }
  json report = json{{"format", "glidepath plan v1"},
              {"plan_bytes", program.blob.size()},
              {"plan_bytes_per_s", program.duration_s() > 0 ? program.blob.size() / program.duration_s() : 0.0},
              {"tick_hz", program.tick_hz},
              {"ticks", program.last_tick + 1},
              {"duration_s", program.duration_s()},
              {"tolerance_counts", program.tolerance_counts},
              {"axes", axes},
              {"moves", moves},
              {"certified", CertificationJson(program)},
              {"notes", program.notes}};
  if (!program.shaping.empty()) report["shaping"] = ShapingJson(program);
  return report;
}

json SimSummaryJson(const Program& program) {
  json axes = json::array();
  for (std::size_t a = 0; a < program.axis_count(); ++a) {
    double v = 0, acc = 0, jerk = 0;
    for (const PlannedMove& move : program.moves) {
      v = std::max(v, move.max_velocity[a]);
      acc = std::max(acc, move.max_acceleration[a]);
      jerk = std::max(jerk, move.max_jerk[a]);
    }
    axes.push_back({{"name", program.axes[a].name},
                    {"unit", program.axes[a].unit},
                    {"max_velocity", v},
                    {"max_acceleration", acc},
                    {"max_jerk", jerk}});
  }
  json moves = json::array();
  for (const PlannedMove& move : program.moves) {
    moves.push_back({{"index", move.index},
                     {"last_index", move.last_index},
                     {"profile", ProfileName(move)},
                     {"duration_s", move.duration_s()},
                     {"axes", MoveAxesJson(program, move)}});
  }
  const Certification& c = program.certification;
  return json{{"ticks", program.last_tick + 1},
              {"duration_s", program.duration_s()},
              {"tick_hz", program.tick_hz},
              {"max_deviation_counts", c.max_deviation_counts},
              {"bound_counts", c.bound_counts},
              {"max_unrounded_deviation_counts", c.max_unrounded_deviation_counts},
              {"stream_fnv1a64", c.stream_fnv1a64},
              {"moves", program.moves.size()},
              {"move_list", moves},
              {"plan_bytes", program.blob.size()},
              {"axes", axes},
              {"notes", program.notes}};
}

}  // namespace glidepath::host
