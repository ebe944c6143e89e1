// plot.svg: layout of the time panels, the path panel, the legend and the run's figures.
#include "glidepath/host/output/plot_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "glidepath/host/output/sim_figures.h"
#include "glidepath/host/output/svg_builder.h"

namespace glidepath::host {

namespace {

constexpr double kWidth = 1320.0;
constexpr double kHeaderHeight = 96.0;
constexpr double kPanelOuterWidth = kWidth / 3.0;
constexpr double kPanelPadLeft = 74.0;
constexpr double kPanelPadRight = 16.0;
constexpr double kPanelPadTop = 26.0;
constexpr double kPanelPadBottom = 40.0;
constexpr double kPanelInnerHeight = 150.0;
constexpr double kPanelOuterHeight = kPanelPadTop + kPanelInnerHeight + kPanelPadBottom;
constexpr double kPathOuterHeight = 500.0;
constexpr size_t kMaxColumns = 640;  // envelope columns per curve, about two per pixel
constexpr double kLimitHeadroom = 1.5;  // velocity and acceleration panels end at 1.5 x the limit

// "completed: 15001 ticks at 1000 Hz (15.000 s)": the first line of the run's figures.
std::string RunHeadline(const SimProgram& program, const SimReport& report) {
  char line[160];
  std::snprintf(line, sizeof line, "%s: %llu ticks at %u Hz (%.3f s)", SimOutcomeName(report.outcome),
                static_cast<unsigned long long>(report.ticks), program.tick_hz,
                report.ticks > 0 ? (report.ticks - 1.0) / program.tick_hz : 0.0);
  return line;
}

const char* kSetpointColor = "#1f77b4";
const char* kActualColor = "#ff7f0e";
const char* kLoadColor = "#2ca02c";
const char* kLoadStyle = "stroke=\"#2ca02c\" stroke-width=\"1.2\" stroke-dasharray=\"1 2\"";
const char* kDwellFill = "#e6e6e6";
const char* kUnderrunFill = "#ffe0b2";
const char* kStopFill = "#f8d0d0";
const char* kFaultColor = "#d62728";
const char* kTriggerColor = "#2ca02c";

const std::string kLabelStyle = "font-size=\"12\" fill=\"#333333\"";
const std::string kTickStyle = "font-size=\"11\" fill=\"#555555\"";
const std::string kTitleStyle = "font-size=\"13\" font-weight=\"bold\" fill=\"#222222\"";

// A plot area and the data ranges it maps.
struct Frame {
  double x = 0, y = 0, w = 0, h = 0;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  double X(double v) const { return x + (v - x_lo) / (x_hi - x_lo) * w; }
  double Y(double v) const { return y + h - (v - y_lo) / (y_hi - y_lo) * h; }
};

// A full-width panel's plot area at height `oy`, over times 0 .. x_hi seconds.
Frame FullWidthPanel(double oy, double x_hi) {
  Frame f;
  f.x = kPanelPadLeft;
  f.y = oy + kPanelPadTop;
  f.w = kWidth - kPanelPadLeft - kPanelPadRight;
  f.h = kPanelInnerHeight;
  f.x_lo = 0.0;
  f.x_hi = x_hi;
  return f;
}

// Widens an empty or degenerate range, and pads it by 5 % either side.
void PadRange(double* lo, double* hi) {
  if (!std::isfinite(*lo) || !std::isfinite(*hi)) {
    *lo = 0.0;
    *hi = 1.0;
  }
  if (*hi - *lo < 1e-9 * std::max(1.0, std::fabs(*hi))) {
    const double half = std::max(1.0, std::fabs(*hi) * 0.05);
    *lo -= half;
    *hi += half;
    return;
  }
  const double pad = 0.05 * (*hi - *lo);
  *lo -= pad;
  *hi += pad;
}

void DrawFrameAndTicks(SvgBuilder& svg, const Frame& f, const std::string& x_label,
                       const std::string& y_label) {
  const Ticks xt = NiceTicks(f.x_lo, f.x_hi, 6);
  const Ticks yt = NiceTicks(f.y_lo, f.y_hi, 5);
  for (size_t i = 0; i < xt.values.size(); ++i) {
    const double px = f.X(xt.values[i]);
    svg.Line(px, f.y, px, f.y + f.h, "stroke=\"#eeeeee\"");
    svg.Line(px, f.y + f.h, px, f.y + f.h + 4, "stroke=\"#888888\"");
    svg.Text(px, f.y + f.h + 16, xt.labels[i], kTickStyle, "middle");
  }
  for (size_t i = 0; i < yt.values.size(); ++i) {
    const double py = f.Y(yt.values[i]);
    svg.Line(f.x, py, f.x + f.w, py, "stroke=\"#eeeeee\"");
    svg.Line(f.x - 4, py, f.x, py, "stroke=\"#888888\"");
    svg.Text(f.x - 6, py + 4, yt.labels[i], kTickStyle, "end");
  }
  svg.Rect(f.x, f.y, f.w, f.h, "fill=\"none\" stroke=\"#888888\"");
  svg.Text(f.x + f.w / 2, f.y + f.h + 32, x_label, kLabelStyle, "middle");
  svg.Text(f.x - 58, f.y + f.h / 2, y_label, kLabelStyle, "middle", -90.0);
}

// Min/max columns of one series over the buckets, in the axis's units.
void DrawEnvelope(SvgBuilder& svg, const Frame& f, const PlotRecorder& rec, size_t index,
                  double scale, double tick_s, const std::string& style) {
  const auto& buckets = rec.buckets();
  if (buckets.empty()) return;
  const size_t group = (buckets.size() + kMaxColumns - 1) / kMaxColumns;
  std::string points;
  double last_y = std::numeric_limits<double>::quiet_NaN();
  for (size_t k = 0; k < buckets.size(); k += group) {
    double lo = buckets[k].series[index].min, hi = buckets[k].series[index].max;
    const size_t end = std::min(buckets.size(), k + group);
    for (size_t j = k + 1; j < end; ++j) {
      lo = std::min(lo, buckets[j].series[index].min);
      hi = std::max(hi, buckets[j].series[index].max);
    }
    const double t = 0.5 * (buckets[k].first_tick + buckets[end - 1].last_tick) * tick_s;
    const double px = f.X(t);
    double y1 = f.Y(lo / scale), y2 = f.Y(hi / scale);
    // Start each column at the end nearer the previous point, so the line does not cross itself.
    if (std::isfinite(last_y) && std::fabs(y2 - last_y) < std::fabs(y1 - last_y)) std::swap(y1, y2);
    points += SvgCoord(px) + "," + SvgCoord(y1) + " ";
    if (y2 != y1) points += SvgCoord(px) + "," + SvgCoord(y2) + " ";
    last_y = y2;
  }
  svg.Polyline(points, style);
}

void DrawBand(SvgBuilder& svg, const Frame& f, double t0, double t1, const char* fill) {
  const double x0 = std::max(f.x, f.X(t0));
  const double x1 = std::min(f.x + f.w, f.X(t1));
  svg.Rect(x0, f.y, std::max(1.0, x1 - x0), f.h, std::string("fill=\"") + fill + "\"");
}

// The bands and marks every time panel shares.
void DrawEvents(SvgBuilder& svg, const Frame& f, const SimReport& report, double tick_s,
                bool labels) {
  for (const TickRange& dwell : report.dwells) DrawBand(svg, f, dwell.first * tick_s, dwell.last * tick_s, kDwellFill);
  const SimEvent* underrun = nullptr;
  for (const SimEvent& e : report.events) {
    if (e.kind == SimEvent::Kind::kUnderrunBegin) underrun = &e;
    if (e.kind == SimEvent::Kind::kUnderrunEnd && underrun != nullptr) {
      DrawBand(svg, f, underrun->tick * tick_s, e.tick * tick_s, kUnderrunFill);
      underrun = nullptr;
    }
  }
  if (underrun != nullptr) DrawBand(svg, f, underrun->tick * tick_s, report.ticks * tick_s, kUnderrunFill);
  if (report.stop) {
    DrawBand(svg, f, report.stop->request_tick * tick_s, report.stop->rest_tick * tick_s, kStopFill);
  }
  for (const SimEvent& e : report.events) {
    const double px = f.X(e.tick * tick_s);
    if (e.kind == SimEvent::Kind::kFault) {
      svg.Line(px, f.y, px, f.y + f.h,
               std::string("stroke=\"") + kFaultColor + "\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"");
      if (labels) {
        // Right of the line, or left of it near the panel's right edge.
        const bool left = px > f.x + f.w - 80;
        svg.Text(left ? px - 3 : px + 3, f.y + 12, e.label,
                 std::string("font-size=\"11\" fill=\"") + kFaultColor + "\"", left ? "end" : "start");
      }
    } else if (e.kind == SimEvent::Kind::kTrigger) {
      svg.Line(px, f.y + f.h - 10, px, f.y + f.h, std::string("stroke=\"") + kTriggerColor + "\" stroke-width=\"2\"");
    }
  }
}

void DrawTimePanel(SvgBuilder& svg, double ox, double oy, int panel_id, const PlotRecorder& rec,
                   const SimProgram& program, const SimReport& report, size_t axis, int quantity,
                   bool has_load) {
  static const char* kQuantity[] = {"position", "velocity", "acceleration"};
  static const char* kSuffix[] = {"", "/s", "/s\u00b2"};
  const SimAxis& a = program.axes[axis];
  const double tick_s = 1.0 / program.tick_hz;
  const size_t sp = axis * kPlotSeriesCount + 2 * quantity;
  const size_t act = sp + 1;
  const double scale = a.counts_per_unit;

  Frame f;
  f.x = ox + kPanelPadLeft;
  f.y = oy + kPanelPadTop;
  f.w = kPanelOuterWidth - kPanelPadLeft - kPanelPadRight;
  f.h = kPanelInnerHeight;
  f.x_lo = 0.0;
  f.x_hi = std::max(tick_s, (rec.ticks() > 0 ? rec.ticks() - 1 : 0) * tick_s);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& b : rec.buckets()) {
    for (size_t s : {sp, act}) {
      lo = std::min(lo, b.series[s].min / scale);
      hi = std::max(hi, b.series[s].max / scale);
    }
  }
  // Velocity and acceleration panels show the axis's limit, and stop a little beyond it: an
  // underrun's or a stop's jump would otherwise flatten every other curve to a line.
  double limit = 0.0;  // 0: none
  if (quantity == 1 && a.v_max) limit = *a.v_max;
  if (quantity == 2 && a.a_max) limit = *a.a_max;
  bool clipped = false;
  if (limit > 0.0) {
    const double cap = kLimitHeadroom * limit;
    clipped = lo < -cap || hi > cap;
    lo = std::max(lo, -cap);
    hi = std::min(hi, cap);
  }
  PadRange(&lo, &hi);
  f.y_lo = lo;
  f.y_hi = hi;

  const std::string unit = AxisUnitName(a) + kSuffix[quantity];
  svg.Text(ox + kPanelPadLeft, oy + 18, a.name + ": " + kQuantity[quantity] + " (" + unit + ")", kTitleStyle);
  const std::string clip = "clip" + std::to_string(panel_id);
  svg.BeginClip(clip, f.x, f.y, f.w, f.h);
  DrawEvents(svg, f, report, tick_s, quantity == 0);
  // The motor first, so that the setpoint stays visible on top of it.
  DrawEnvelope(svg, f, rec, act, scale, tick_s,
               std::string("stroke=\"") + kActualColor + "\" stroke-width=\"1.6\" stroke-dasharray=\"5 3\"");
  DrawEnvelope(svg, f, rec, sp, scale, tick_s,
               std::string("stroke=\"") + kSetpointColor + "\" stroke-width=\"1.2\"");
  if (has_load && quantity == 0) {
    DrawEnvelope(svg, f, rec, axis * kPlotSeriesCount + kLoadPosition, scale, tick_s, kLoadStyle);
  }
  if (limit > 0.0) {
    for (double sign : {1.0, -1.0}) {
      const double y = f.Y(sign * limit);
      if (y < f.y || y > f.y + f.h) continue;
      svg.Line(f.x, y, f.x + f.w, y, "stroke=\"#777777\" stroke-width=\"1\" stroke-dasharray=\"2 3\"");
      svg.Text(f.x + f.w - 4, y - 3, sign > 0 ? (quantity == 1 ? "v_max" : "a_max") : "", kTickStyle, "end");
    }
  }
  svg.EndClip();
  if (clipped) {
    char note[64];
    std::snprintf(note, sizeof note, "clipped at \u00b1%.1f \u00d7 %s", kLimitHeadroom,
                  quantity == 1 ? "v_max" : "a_max");
    svg.Text(f.x + f.w, oy + 18, note, kTickStyle, "end");
  }
  DrawFrameAndTicks(svg, f, "time (s)", unit);
}

// The load's swing on its spring (load - motor) against time, the whole width: the ringing
// after each stop that residual_vibration measures.
void DrawLoadPanel(SvgBuilder& svg, double oy, const PlotRecorder& rec, const SimProgram& program,
                   const PlantConfig& plants, const SimReport& report, size_t axis) {
  const SimAxis& a = program.axes[axis];
  const double tick_s = 1.0 / program.tick_hz;
  const size_t series = axis * kPlotSeriesCount + kLoadDeflection;
  Frame f = FullWidthPanel(oy, std::max(tick_s, (rec.ticks() > 0 ? rec.ticks() - 1 : 0) * tick_s));
  double lo = 0.0, hi = 0.0;
  for (const auto& b : rec.buckets()) {
    lo = std::min(lo, b.series[series].min / a.counts_per_unit);
    hi = std::max(hi, b.series[series].max / a.counts_per_unit);
  }
  PadRange(&lo, &hi);
  f.y_lo = lo;
  f.y_hi = hi;
  char title[160];
  std::snprintf(title, sizeof title, "%s: load on its %.3g Hz mount, minus the carriage (%s)",
                a.name.c_str(), plants.axes[axis].resonance->freq_hz, AxisUnitName(a).c_str());
  svg.Text(kPanelPadLeft, oy + 18, title, kTitleStyle);
  svg.BeginClip("clip_load" + std::to_string(axis), f.x, f.y, f.w, f.h);
  DrawEvents(svg, f, report, tick_s, false);
  DrawEnvelope(svg, f, rec, series, a.counts_per_unit, tick_s,
               std::string("stroke=\"") + kLoadColor + "\" stroke-width=\"1.2\"");
  svg.EndClip();
  DrawFrameAndTicks(svg, f, "time (s)", AxisUnitName(a));
}

void DrawPath(SvgBuilder& svg, double ox, double oy, double ow, double oh, const PlotRecorder& rec,
              const SimProgram& program, const SimReport& report) {
  const SimAxis& ax = program.axes[0];
  const SimAxis& ay = program.axes[1];
  Frame f;
  f.x = ox + kPanelPadLeft;
  f.y = oy + kPanelPadTop;
  f.w = ow - kPanelPadLeft - kPanelPadRight;
  f.h = oh - kPanelPadTop - kPanelPadBottom;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const auto& b : rec.buckets()) {
    for (const std::vector<double>* p : {&b.path_setpoint, &b.path_actual}) {
      x_lo = std::min(x_lo, (*p)[0] / ax.counts_per_unit);
      x_hi = std::max(x_hi, (*p)[0] / ax.counts_per_unit);
      y_lo = std::min(y_lo, (*p)[1] / ay.counts_per_unit);
      y_hi = std::max(y_hi, (*p)[1] / ay.counts_per_unit);
    }
  }
  PadRange(&x_lo, &x_hi);
  PadRange(&y_lo, &y_hi);
  // The same scale on both axes when they share a unit, so that the path keeps its shape.
  if (ax.unit == ay.unit) {
    const double per_px = std::max((x_hi - x_lo) / f.w, (y_hi - y_lo) / f.h);
    const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
    x_lo = cx - 0.5 * per_px * f.w;
    x_hi = cx + 0.5 * per_px * f.w;
    y_lo = cy - 0.5 * per_px * f.h;
    y_hi = cy + 0.5 * per_px * f.h;
  }
  f.x_lo = x_lo;
  f.x_hi = x_hi;
  f.y_lo = y_lo;
  f.y_hi = y_hi;

  svg.Text(f.x, oy + 18, "path: " + ay.name + " against " + ax.name, kTitleStyle);
  svg.BeginClip("clip_path", f.x, f.y, f.w, f.h);
  for (int which = 0; which < 2; ++which) {
    std::string points;
    for (const auto& b : rec.buckets()) {
      const std::vector<double>& p = which == 0 ? b.path_setpoint : b.path_actual;
      points += SvgCoord(f.X(p[0] / ax.counts_per_unit)) + "," + SvgCoord(f.Y(p[1] / ay.counts_per_unit)) + " ";
    }
    const std::vector<double>& last = which == 0 ? rec.final_setpoint() : rec.final_actual();
    points += SvgCoord(f.X(last[0] / ax.counts_per_unit)) + "," + SvgCoord(f.Y(last[1] / ay.counts_per_unit));
    svg.Polyline(points, which == 0 ? std::string("stroke=\"") + kSetpointColor + "\" stroke-width=\"1.8\""
                                    : std::string("stroke=\"") + kActualColor +
                                          "\" stroke-width=\"1.3\" stroke-dasharray=\"5 3\"");
  }
  if (!rec.buckets().empty()) {
    const auto& first = rec.buckets().front().path_setpoint;
    svg.Circle(f.X(first[0] / ax.counts_per_unit), f.Y(first[1] / ay.counts_per_unit), 5,
               "fill=\"#2ca02c\" stroke=\"#ffffff\"");
    const auto& last = rec.final_setpoint();
    svg.Rect(f.X(last[0] / ax.counts_per_unit) - 5, f.Y(last[1] / ay.counts_per_unit) - 5, 10, 10,
             report.stop ? "fill=\"#d62728\" stroke=\"#ffffff\"" : "fill=\"#333333\" stroke=\"#ffffff\"");
  }
  svg.EndClip();
  DrawFrameAndTicks(svg, f, ax.name + " (" + AxisUnitName(ax) + ")", ay.name + " (" + AxisUnitName(ay) + ")");
  svg.Text(f.x + f.w - 6, f.y + 14, "\u25cf start   \u25a0 end" + std::string(report.stop ? " (stopped)" : ""),
           kTickStyle, "end");
}

// Path speed against time over the whole width, the maximum-velocity curve (what the limits
// alone allow at that place) drawn behind it, so that the binding constraint shows where the
// speed touches it.
void DrawSpeedPanel(SvgBuilder& svg, double oy, const SimProgram& program, const SimReport& report) {
  Frame f = FullWidthPanel(oy, std::max(1.0 / program.tick_hz, program.duration_s()));
  double top = 0;
  for (const PathSpeedPoint& p : program.path_speed) top = std::max(top, p.v);
  double lo = 0, hi = top * kLimitHeadroom;
  PadRange(&lo, &hi);
  f.y_lo = lo;
  f.y_hi = hi;
  svg.Text(f.x, oy + 18, "path speed of the optimal moves, and the maximum-velocity curve behind it", kTitleStyle);
  svg.BeginClip("clip_speed", f.x, f.y, f.w, f.h);
  DrawEvents(svg, f, report, 1.0 / program.tick_hz, false);
  for (int which = 0; which < 2; ++which) {
    std::string points;
    double last_t = -1;
    for (const PathSpeedPoint& p : program.path_speed) {
      if (p.t_s < last_t && !points.empty()) {  // the next move: a new line
        svg.Polyline(points, which == 0 ? "stroke=\"#bbbbbb\" stroke-width=\"3\"" : "stroke=\"#1f77b4\" stroke-width=\"1.4\"");
        points.clear();
      }
      last_t = p.t_s;
      const double v = which == 0 ? std::min(p.v_limit, hi) : p.v;
      points += SvgCoord(f.X(p.t_s)) + "," + SvgCoord(f.Y(v)) + " ";
    }
    if (!points.empty()) {
      svg.Polyline(points, which == 0 ? "stroke=\"#bbbbbb\" stroke-width=\"3\"" : "stroke=\"#1f77b4\" stroke-width=\"1.4\"");
    }
  }
  svg.EndClip();
  svg.Text(f.x + f.w - 4, f.y + 14, "grey: maximum-velocity curve; blue: planned path speed", kTickStyle, "end");
  DrawFrameAndTicks(svg, f, "time (s)", "path speed");
}

void DrawLegend(SvgBuilder& svg, double x, double y, bool has_load) {
  auto swatch_band = [&](double at, const char* fill, const char* label) {
    svg.Rect(at, y - 10, 22, 12, std::string("fill=\"") + fill + "\" stroke=\"#bbbbbb\"");
    svg.Text(at + 28, y, label, kLabelStyle);
  };
  svg.Line(x, y - 4, x + 26, y - 4, std::string("stroke=\"") + kSetpointColor + "\" stroke-width=\"2\"");
  svg.Text(x + 32, y, "setpoint", kLabelStyle);
  svg.Line(x + 100, y - 4, x + 126, y - 4,
           std::string("stroke=\"") + kActualColor + "\" stroke-width=\"2\" stroke-dasharray=\"5 3\"");
  svg.Text(x + 132, y, "motor (plant)", kLabelStyle);
  swatch_band(x + 240, kDwellFill, "dwell");
  swatch_band(x + 320, kUnderrunFill, "underrun");
  swatch_band(x + 420, kStopFill, "controlled stop");
  svg.Line(x + 560, y - 10, x + 560, y + 2,
           std::string("stroke=\"") + kFaultColor + "\" stroke-width=\"2\" stroke-dasharray=\"4 2\"");
  svg.Text(x + 568, y, "fault", kLabelStyle);
  svg.Line(x + 620, y - 10, x + 620, y + 2, std::string("stroke=\"") + kTriggerColor + "\" stroke-width=\"2\"");
  svg.Text(x + 628, y, "trigger pulse", kLabelStyle);
  if (has_load) {
    svg.Line(x + 730, y - 4, x + 756, y - 4, kLoadStyle);
    svg.Text(x + 762, y, "load (on its spring)", kLabelStyle);
  }
}

}  // namespace

std::string RenderPlotSvg(const std::string& title, const SimProgram& program,
                          const PlantConfig& plants, const SimReport& report,
                          const PlotRecorder& recorder) {
  const size_t axes = program.axes.size();
  size_t loads = 0;  // axes with a resonance: a panel more each, under the axis's row
  for (size_t i = 0; i < axes; ++i) loads += plants.axes[i].resonance ? 1 : 0;
  const bool has_path = axes >= 2;
  const double path_height = kPathOuterHeight;
  const bool has_speed = !program.path_speed.empty();
  const double speed_height = has_speed ? kPanelOuterHeight : 0.0;
  const double rows_height = (axes + loads) * kPanelOuterHeight;
  const double height = kHeaderHeight + rows_height + speed_height + path_height + 10;
  SvgBuilder svg(kWidth, height);

  svg.Text(16, 28, title, "font-size=\"18\" font-weight=\"bold\" fill=\"#111111\"");
  svg.Text(16, 50, report.message, "font-size=\"13\" fill=\"#333333\"");
  DrawLegend(svg, 16, 80, loads > 0);

  int panel = 0;
  double row_y = kHeaderHeight;
  for (size_t i = 0; i < axes; ++i) {
    const bool has_load = plants.axes[i].resonance.has_value();
    for (int q = 0; q < 3; ++q) {
      DrawTimePanel(svg, q * kPanelOuterWidth, row_y, panel++, recorder, program, report, i, q,
                    has_load);
    }
    row_y += kPanelOuterHeight;
    if (has_load) {
      DrawLoadPanel(svg, row_y, recorder, program, plants, report, i);
      row_y += kPanelOuterHeight;
    }
  }
  if (has_speed) DrawSpeedPanel(svg, kHeaderHeight + rows_height, program, report);
  const double bottom = kHeaderHeight + rows_height + speed_height;
  double text_x = 16;
  if (has_path) {
    DrawPath(svg, 0, bottom, 2 * kPanelOuterWidth * 0.75, path_height, recorder, program, report);
    text_x = 2 * kPanelOuterWidth * 0.75 + 24;
  }
  svg.Text(text_x, bottom + 18, "the run", kTitleStyle);
  double y = bottom + 42;
  std::vector<std::string> lines = {RunHeadline(program, report)};
  for (std::string& line : SimFigureLines(program, plants, report)) lines.push_back(std::move(line));
  if (report.outcome != SimOutcome::kCompleted) lines.push_back(report.message);
  for (const std::string& line : lines) {
    svg.Text(text_x, y, line, "font-size=\"12\" fill=\"#222222\"");
    y += 18;
  }
  return svg.Finish();
}

}  // namespace glidepath::host
