// PlanReportJson and SimSummaryJson.
#include "glidepath/host/output/plan_reports.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"
#include "glidepath/host/shaping/shaper.h"
#include "glidepath/profile/profile_desc.h"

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

JsonRows::JsonRows(std::string file) : file_(std::move(file)), rows_(std::tmpfile()) {
  if (rows_ == nullptr)
    throw InputError(file_, "",
                     std::string("cannot make a temporary file: ") + std::strerror(errno));
}

JsonRows::~JsonRows() { std::fclose(rows_); }

const std::string& JsonRows::Marker() {
  static const std::string kMarker = "glidepath: the rows of this array";
  return kMarker;
}

void JsonRows::Add(const json& row) {
  const std::string text = (count_ == 0 ? "" : ",\n") + IndentedRow(row);
  if (std::fwrite(text.data(), 1, text.size(), rows_) != text.size()) {
    throw InputError(file_, "",
                     std::string("cannot write a temporary file: ") + std::strerror(errno));
  }
  ++count_;
}

void JsonRows::Write(std::ostream& out, const json& document) {
  // The document dumped with the marker where the rows go, and the rows put there.
  const std::string text = document.dump(2);
  const std::string quoted = "\"" + Marker() + "\"";
  const std::size_t at = text.find(quoted);
  if (at == std::string::npos) throw std::logic_error(file_ + ": no place for the rows");
  out.write(text.data(), static_cast<std::streamsize>(at));
  if (count_ == 0) {
    out << "[]";
  } else {
    out << "[\n";
    if (std::fflush(rows_) != 0 || std::fseek(rows_, 0, SEEK_SET) != 0) {
      throw InputError(file_, "",
                       std::string("cannot read a temporary file: ") + std::strerror(errno));
    }
    std::vector<char> buffer(1 << 16);
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), rows_)) > 0;) {
      out.write(buffer.data(), static_cast<std::streamsize>(n));
    }
    if (std::ferror(rows_) != 0) throw InputError(file_, "", "cannot read a temporary file");
    out << "\n  ]";
  }
  out.write(text.data() + at + quoted.size(), static_cast<std::streamsize>(text.size() - at - quoted.size()));
  out << "\n";
}

void PlanReportRows::Add(const Program& program, const PlannedMove& move) {
  rows_.Add(MoveReportJson(program, move));
}

void PlanReportRows::Write(std::ostream& out, const Program& program) {
  if (rows_.count() == 0) throw std::logic_error("report.json: no move rows");
  rows_.Write(out, PlanReportAround(program, JsonRows::Marker()));
}

namespace {

json SimMoveRow(const Program& program, const PlannedMove& move) {
  return {{"index", move.index},
          {"last_index", move.last_index},
          {"profile", ProfileName(move)},
          {"duration_s", move.duration_s()},
          {"axes", MoveAxesJson(program, move)}};
}

// summary.json around its move rows, with the axes' maxima over the moves.
json SimSummaryAround(const Program& program, const std::vector<double>& max_velocity,
                      const std::vector<double>& max_acceleration,
                      const std::vector<double>& max_jerk, json moves) {
  json axes = json::array();
  for (std::size_t a = 0; a < program.axis_count(); ++a) {
    axes.push_back({{"name", program.axes[a].name},
                    {"unit", program.axes[a].unit},
                    {"max_velocity", max_velocity.at(a)},
                    {"max_acceleration", max_acceleration.at(a)},
                    {"max_jerk", max_jerk.at(a)}});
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
              {"move_list", std::move(moves)},
              {"plan_bytes", program.plan_bytes},
              {"axes", axes},
              {"notes", program.notes}};
}

// The running per-axis maxima of the moves' figures.
void KeepMaxima(const PlannedMove& move, std::size_t axes, std::vector<double>* v,
                std::vector<double>* acc, std::vector<double>* jerk) {
  v->resize(axes, 0.0);
  acc->resize(axes, 0.0);
  jerk->resize(axes, 0.0);
  for (std::size_t a = 0; a < axes; ++a) {
    (*v)[a] = std::max((*v)[a], move.max_velocity[a]);
    (*acc)[a] = std::max((*acc)[a], move.max_acceleration[a]);
    (*jerk)[a] = std::max((*jerk)[a], move.max_jerk[a]);
  }
}

}  // namespace

json SimSummaryJson(const Program& program) {
  std::vector<double> v(program.axis_count()), acc(program.axis_count()),
      jerk(program.axis_count());
  json moves = json::array();
  for (const PlannedMove& move : program.moves) {
    KeepMaxima(move, program.axis_count(), &v, &acc, &jerk);
    moves.push_back(SimMoveRow(program, move));
  }
  return SimSummaryAround(program, v, acc, jerk, std::move(moves));
}

void SimSummaryRows::Add(const Program& program, const PlannedMove& move) {
  KeepMaxima(move, program.axis_count(), &max_velocity_, &max_acceleration_, &max_jerk_);
  rows_.Add(SimMoveRow(program, move));
}

void SimSummaryRows::Write(std::ostream& out, const Program& program, const json& sim) {
  const std::size_t axes = program.axis_count();
  max_velocity_.resize(axes, 0.0);
  max_acceleration_.resize(axes, 0.0);
  max_jerk_.resize(axes, 0.0);
  json summary =
      SimSummaryAround(program, max_velocity_, max_acceleration_, max_jerk_, JsonRows::Marker());
  summary["sim"] = sim;
  rows_.Write(out, summary);
}

}  // namespace glidepath::host
