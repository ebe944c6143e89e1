// Tests of the outputs: trace.csv's format, the plot recorder's bounded buckets, plot.svg's content.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/output/plot_recorder.h"
#include "glidepath/host/output/plot_svg.h"
#include "glidepath/host/output/svg_builder.h"
#include "glidepath/host/output/trace_csv.h"
#include "glidepath/host/sim/simulation.h"
#include "synthetic_program.h"

namespace glidepath::host {
namespace {

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(TraceCsv, MilliFormatting) {
  std::string out;
  for (double v : {0.0, -0.0004, -0.0006, 1.2345, -12.5, 123456.0}) {
    AppendMilli(out, v);
    out += ' ';
  }
  EXPECT_EQ(out, "0.000 0.000 -0.001 1.235 -12.500 123456.000 ");
}

TEST(TraceCsv, HeaderAndRows) {
  SimProgram program;
  program.tick_hz = 3;
  program.axes = {SimAxis{"x", "mm", 1.0, {}, {}}, SimAxis{"y", "mm", 1.0, {}, {}}};
  std::ostringstream out;
  {
    TraceCsvWriter writer(out, program);
    TraceRow row;
    row.axis_count = 2;
    row.tick = 4;
    row.axes[0] = TraceAxis{-12, 0.0, -11.25, 0.0, 0.0, -0.75};
    row.axes[1] = TraceAxis{7, 0.0, 7.0, 0.0, 0.0, 0.0};
    row.trigger = true;
    row.state = SourceState::kUnderrun;
    writer.Row(row);
  }
  EXPECT_EQ(out.str(),
            "tick,time_s,x_setpoint,x_actual,x_error,y_setpoint,y_actual,y_error,trigger,state\n"
            "4,1.333333,-12,-11.250,-0.750,7,7.000,0.000,1,underrun\n");
}

TEST(PlotRecorder, StaysBoundedAndKeepsEverySpike) {
  SimProgram program;
  program.tick_hz = 1000;
  program.axes = {SimAxis{"x", "mm", 1.0, {}, {}}};
  PlotRecorder recorder(program, 64);
  TraceRow row;
  row.axis_count = 1;
  for (uint64_t t = 0; t < 100000; ++t) {
    row.tick = t;
    row.axes[0].setpoint = t == 77777 ? 5000 : static_cast<int32_t>(t % 10);
    row.axes[0].actual = static_cast<double>(t % 10);
    recorder.Row(row);
  }
  EXPECT_LE(recorder.buckets().size(), 64u);
  EXPECT_GE(recorder.buckets().size(), 32u);
  EXPECT_EQ(recorder.buckets().front().first_tick, 0u);
  EXPECT_EQ(recorder.buckets().back().last_tick, 99999u);
  double peak = 0.0;
  uint64_t covered = 0;
  for (const auto& b : recorder.buckets()) {
    peak = std::max(peak, b.series[kSetpointPosition].max);
    covered += b.last_tick - b.first_tick + 1;
    EXPECT_EQ(b.series[kActualPosition].min, 0.0);
  }
  EXPECT_EQ(peak, 5000.0);
  EXPECT_EQ(covered, 100000u);
}

TEST(SvgBuilder, NiceTicksAndEscapes) {
  const Ticks t = NiceTicks(-0.3, 1.7, 5);
  ASSERT_EQ(t.labels.size(), 4u);
  EXPECT_EQ(t.labels.front(), "0.0");
  EXPECT_EQ(t.labels.back(), "1.5");
  const Ticks big = NiceTicks(0, 120000, 5);
  EXPECT_EQ(big.labels[1], "20000");
  EXPECT_TRUE(NiceTicks(1, 1, 5).values.empty());
  EXPECT_EQ(SvgEscape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
  EXPECT_EQ(SvgCoord(-0.04), "0.0");
}

}  // namespace

// A synthetic slider run with a starve and an e-stop, rendered (plot_render_test.cc shows it to
// Chromium).
std::string RenderSliderRun(SimReport* report_out) {
  const synthetic::Synthetic s = synthetic::CameraSlider();
  auto source = s.Source();
  FakeClock clock(s.program.tick_hz);
  PlantConfig plants;
  plants.axes.resize(3);
  plants.axes[0].stepper = true;
  SimRig rig(s.program, plants);
  PlotRecorder recorder(s.program);
  SimRunOptions options;
  options.sinks.push_back(&recorder);
  std::vector<Fault> faults(2);
  faults[0].type = FaultType::kStarve;
  faults[0].at_tick = 1200;
  faults[0].duration_s = 0.2;
  faults[0].duration_ticks = 200;
  faults[1].type = FaultType::kEstop;
  faults[1].at_tick = 7000;
  const SimReport report = RunSimulation(s.program, faults, *source, clock, rig, options);
  if (report_out != nullptr) *report_out = report;
  return RenderPlotSvg("camera slider (synthetic)", s.program, plants, report, recorder);
}

namespace {

TEST(PlotSvg, HasLabelledPanelsLegendAndMarks) {
  SimReport report;
  const std::string svg = RenderSliderRun(&report);
  ASSERT_EQ(report.outcome, SimOutcome::kStopped);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  for (const char* label : {"slide: position (mm)", "slide: velocity (mm/s)", "slide: acceleration (mm/s\u00b2)",
                            "pan: position (deg)", "tilt: acceleration (deg/s\u00b2)", "time (s)",
                            "path: pan against slide", "setpoint", "motor (plant)", "dwell", "underrun",
                            "controlled stop", "fault", "trigger pulse", "starve 0.2 s", "e-stop",
                            "slide (stepper)", "pan (servo 25 Hz, \u03b6 0.7)", "stop (e-stop)"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  // 9 time panels with two curves each, and the path's two.
  EXPECT_EQ(Count(svg, "<polyline"), 20u);
  EXPECT_EQ(Count(svg, "<text"), Count(svg, "</text>"));
  EXPECT_EQ(Count(svg, "<g "), Count(svg, "</g>"));
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  EXPECT_LT(svg.size(), 600000u);
}

}  // namespace
}  // namespace glidepath::host

#include <filesystem>
#include <fstream>

#include "glidepath/host/output/sim_outputs.h"

namespace glidepath::host {
namespace {

TEST(SimOutputs, WritesTraceAndPlotAndSummaries) {
  const synthetic::Synthetic s = synthetic::CameraSlider();
  auto source = s.Source();
  PlantConfig plants;
  plants.axes.resize(3);
  plants.axes[0].stepper = true;
  Fault estop;
  estop.type = FaultType::kEstop;
  estop.at_tick = 4000;
  char pattern[] = "/tmp/glidepath_simout_XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string dir = std::string(pattern) + "/out";
  SimRunResult result;
  {
    OutputDir out(dir);
    SimRunSettings settings;
    settings.title = "slider";
    settings.progress = false;
    result = RunSimulationToDir(s.program, plants, {estop}, *source, settings, out);
    out.Commit();
  }
  ASSERT_EQ(result.report.outcome, SimOutcome::kStopped);
  std::ifstream trace(dir + "/trace.csv");
  std::string line;
  size_t lines = 0;
  std::string last;
  while (std::getline(trace, line)) {
    ++lines;
    last = line;
  }
  EXPECT_EQ(lines, result.report.ticks + 1);
  EXPECT_NE(last.find(",stopped"), std::string::npos) << last;
  std::ifstream plot(dir + "/plot.svg");
  std::getline(plot, line);
  EXPECT_EQ(line.rfind("<?xml", 0), 0u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/.trace.csv.partial"));

  const nlohmann::json j = SimResultJson(s.program, plants, result);
  EXPECT_EQ(j["outcome"], "stopped");
  EXPECT_EQ(j["axes"]["slide"]["kind"], "stepper");
  EXPECT_EQ(j["axes"]["pan"]["kind"], "servo");
  EXPECT_EQ(j["stop"]["cause"], "e-stop");
  EXPECT_DOUBLE_EQ(j["stop"]["request_s"].get<double>(), 4.0);
  EXPECT_FALSE(j.contains("jitter_us"));
  const std::string text = SimResultText(s.program, plants, result);
  EXPECT_EQ(text.rfind("sim: e-stop at 4.000 s: every axis at rest at", 0), 0u) << text;
  // The same figures as plot.svg's (SimFigureLines), indented under the message.
  EXPECT_NE(text.find("\n  slide (stepper): "), std::string::npos) << text;
  EXPECT_NE(text.find("\n  stop (e-stop): requested at 4.000 s"), std::string::npos) << text;
  EXPECT_NE(text.find("\n    pan: from "), std::string::npos) << text;
  std::filesystem::remove_all(pattern);
}

}  // namespace
}  // namespace glidepath::host
