// Every example under host_sim/examples/ through `glidepath sim`: exit 0, the four files consistent
// with each other and the scenario, following error within the plant's prediction, steps counted;
// the camera slider's trigger pulses where its moves and dwells put them.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "sim_checks.h"

namespace glidepath::cli_testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ExampleRun {
  json scenario;
  CliRun run;
  SimFiles files;
};

ExampleRun SimulateExample(const fs::path& example) {
  const fs::path work = TestWorkDir("sim_cli_test_work");
  const fs::path out = work / "out";
  fs::remove_all(out);
  ExampleRun result;
  result.scenario = json::parse(Slurp(example));
  result.run = RunGlidepath("sim " + example.string() + " -o " + out.string(), work);
  if (result.run.status == 0) result.files = ReadSimFiles(out);
  return result;
}

class Example : public ::testing::TestWithParam<fs::path> {};

TEST_P(Example, SimulatesCompletelyWithConsistentOutputs) {
  const ExampleRun example = SimulateExample(GetParam());
  ASSERT_EQ(example.run.status, 0) << example.run.out << example.run.err;
  EXPECT_EQ(example.run.err, "");
  const SimFiles& files = example.files;
  EXPECT_EQ(files.summary["sim"]["outcome"], "completed");
  EXPECT_EQ(files.summary["sim"]["ticks"], files.summary["ticks"]);
  // The fakes received exactly the plan's stream, every tick of it.
  EXPECT_EQ(files.summary["sim"]["streamed_fnv1a64"], files.summary["stream_fnv1a64"]);
  ExpectConsistentSimFiles(example.scenario, files, files.setpoints.rows.size());

  // One pulse per move that asks for one, as long as the scenario says, inside its dwell.
  const uint32_t tick_hz = example.scenario["tick_hz"];
  std::vector<long long> pulse_ticks;
  for (const json& move : example.scenario["moves"]) {
    if (move.contains("trigger_pulse_s")) pulse_ticks.push_back(std::lround(move["trigger_pulse_s"].get<double>() * tick_hz));
  }
  const auto pulses = TriggerPulses(files);
  ASSERT_EQ(pulses.size(), pulse_ticks.size());
  EXPECT_EQ(files.summary["sim"]["trigger_pulses"], pulses.size());
  for (std::size_t i = 0; i < pulses.size(); ++i) {
    EXPECT_EQ(pulses[i].second - pulses[i].first + 1, pulse_ticks[i]) << "pulse " << i;
    for (long long tick = pulses[i].first; tick <= pulses[i].second; ++tick) {
      for (std::size_t a = 0; a < example.scenario["axes"].size(); ++a) {
        ASSERT_EQ(TraceSetpoint(files, tick, a), TraceSetpoint(files, pulses[i].first - 1, a)) << "moving at tick " << tick;
      }
    }
  }
}

std::string ExampleName(const ::testing::TestParamInfo<fs::path>& info) {
  std::string name = info.param.stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(HostSimExamples, Example, ::testing::ValuesIn(ExampleScenarios()), ExampleName);

// The time-lapse's timing, from the README's rule: move i of K = round(2.0 s x 1 kHz) = 2000
// ticks starts on tick 3000 i (after the dwell of D = 1000 ticks before it, sharing a tick); the
// slide's MZV shaper (20 Hz, zeta 0.05: T_n = 0.0375 s) lets its motion settle c = ceil(37.5) =
// 38 ticks into the dwell, and the pulse of P = 50 ticks comes then: 3000 i + 2039 .. 3000 i +
// 2088; the program lasts c ticks longer.
TEST(CameraSlider, TriggerPulsesAtTheStartOfEachDwell) {
  const ExampleRun example = SimulateExample(fs::path(GLIDEPATH_SOURCE_DIR) / "host_sim/examples/camera_slider.json");
  ASSERT_EQ(example.run.status, 0) << example.run.err;
  const auto pulses = TriggerPulses(example.files);
  ASSERT_EQ(pulses.size(), 5u);
  for (long long i = 0; i < 5; ++i) {
    EXPECT_EQ(pulses[i].first, 3000 * i + 2001 + 38) << "pulse " << i;
    EXPECT_EQ(pulses[i].second, 3000 * i + 2050 + 38) << "pulse " << i;
  }
  EXPECT_EQ(example.files.trace.rows.size(), 15001u + 38u);
  EXPECT_NE(example.run.out.find("trigger pulses: 5 "), std::string::npos) << example.run.out;
}

}  // namespace
}  // namespace glidepath::cli_testing
