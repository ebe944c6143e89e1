// PlanReportJson and SimSummaryJson.
#include "glidepath/host/output/plan_reports.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "glidepath/common/input_error.h"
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

json MoveReportJson(const Program& program, const PlannedMove& move) {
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
  return entry;
}

namespace {

// report.json around its move rows.
json PlanReportAround(const Program& program, json moves) {
  json axes = json::array();
  for (const AxisSpec& axis : program.axes) {
    axes.push_back({{"name", axis.name}, {"unit", axis.unit}, {"counts_per_unit", axis.counts_per_unit}});
  }
  const double plan_bytes = static_cast<double>(program.plan_bytes);
  json report = json{{"format", "glidepath plan v1"},
              {"plan_bytes", program.plan_bytes},
              {"plan_bytes_per_s", program.duration_s() > 0 ? plan_bytes / program.duration_s() : 0.0},
              {"tick_hz", program.tick_hz},
              {"ticks", program.last_tick + 1},
              {"duration_s", program.duration_s()},
              {"tolerance_counts", program.tolerance_counts},
              {"axes", axes},
              {"moves", std::move(moves)},
              {"certified", CertificationJson(program)},
              {"notes", program.notes}};
  if (!program.shaping.empty()) report["shaping"] = ShapingJson(program);
  return report;
}

// The rows' text where a value stands at depth 2 of a dump(2): every line 4 spaces in.
std::string IndentedRow(const json& row) {
  const std::string text = row.dump(2);
  std::string out = "    ";
  for (const char c : text) {
    out += c;
    if (c == '\n') out += "    ";
  }
  return out;
}

}  // namespace

json PlanReportJson(const Program& program) {
  json moves = json::array();
  for (const PlannedMove& move : program.moves) moves.push_back(MoveReportJson(program, move));
  return PlanReportAround(program, std::move(moves));
}

PlanReportRows::PlanReportRows() : rows_(std::tmpfile()) {
  if (rows_ == nullptr) throw InputError("report.json", "", std::string("cannot make a temporary file: ") + std::strerror(errno));
}

PlanReportRows::~PlanReportRows() { std::fclose(rows_); }

void PlanReportRows::Add(const Program& program, const PlannedMove& move) {
  const std::string row = (count_ == 0 ? "" : ",\n") + IndentedRow(MoveReportJson(program, move));
  if (std::fwrite(row.data(), 1, row.size(), rows_) != row.size()) {
    throw InputError("report.json", "", std::string("cannot write a temporary file: ") + std::strerror(errno));
  }
  ++count_;
}

void PlanReportRows::Write(std::ostream& out, const Program& program) {
  // The report with a marker for its moves, dumped as PlanReportJson's, and the rows put there.
  static const std::string kMarker = "glidepath: the move rows";
  const std::string text = PlanReportAround(program, kMarker).dump(2);
  const std::string quoted = "\"" + kMarker + "\"";
  const std::size_t at = text.find(quoted);
  if (at == std::string::npos || count_ == 0) throw std::logic_error("report.json: no move rows");
  out.write(text.data(), static_cast<std::streamsize>(at));
  out << "[\n";
  if (std::fflush(rows_) != 0 || std::fseek(rows_, 0, SEEK_SET) != 0) {
    throw InputError("report.json", "", std::string("cannot read a temporary file: ") + std::strerror(errno));
  }
  std::vector<char> buffer(1 << 16);
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), rows_)) > 0;) {
    out.write(buffer.data(), static_cast<std::streamsize>(n));
  }
  if (std::ferror(rows_) != 0) throw InputError("report.json", "", "cannot read a temporary file");
  out << "\n  ]";
  out.write(text.data() + at + quoted.size(), static_cast<std::streamsize>(text.size() - at - quoted.size()));
  out << "\n";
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
              {"moves", program.move_count},
              {"move_list", moves},
              {"plan_bytes", program.plan_bytes},
              {"axes", axes},
              {"notes", program.notes}};
}

}  // namespace glidepath::host
