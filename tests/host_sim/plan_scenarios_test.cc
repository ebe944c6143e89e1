// The planner end to end (issue 6, "What it must show"): every example and 200 seeded random
// scenarios certified with exact ends and no step backwards; constant speed; determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "glidepath/host/certifier/certifier.h"
#include "glidepath/host/output/setpoints_csv.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/scenario/json_input.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/common/input_error.h"
#include "plan_program_checks.h"
#include "random_scenarios.h"

namespace glidepath::host {
namespace {

namespace fs = std::filesystem;

void PlanAndCheck(const Scenario& scenario, const std::string& what) {
  testing::ProgramChecker checker(scenario);
  PlanOptions options;
  options.observer = &checker;
  const Program program = PlanScenario(scenario, options);
  checker.Verify(program, what);
}

TEST(PlanScenarios, EveryExampleIsCertified) {
  int examples = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(fs::path(GLIDEPATH_SOURCE_DIR) / "host_sim/examples")) {
    if (entry.path().extension() != ".json") continue;
    const Scenario scenario = ReadScenarioFile(entry.path().string());
    PlanAndCheck(scenario, entry.path().filename().string());
    ++examples;
  }
  EXPECT_GE(examples, 4);
}

// The full example in the top-level README is a scenario that plans and certifies.
TEST(PlanScenarios, TheReadmeExampleIsCertified) {
  const std::string readme = ReadTextFile((fs::path(GLIDEPATH_SOURCE_DIR) / "README.md").string());
  const std::size_t section = readme.find("## The scenario file");
  ASSERT_NE(section, std::string::npos);
  const std::size_t begin = readme.find("```json\n", section);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = readme.find("```", begin + 8);
  const Scenario scenario = ParseScenario(readme.substr(begin + 8, end - begin - 8), "README.md");
  PlanAndCheck(scenario, "README example");
}

TEST(PlanScenarios, TwoHundredRandomScenariosAreCertified) {
  testing::RandomScenarios random(20261214);
  for (int i = 0; i < 200; ++i) {
    const nlohmann::json json = random.Next(i);
    const std::string what = "random scenario " + std::to_string(i) + ": " + json.dump();
    try {
      const Scenario scenario = ParseScenario(json.dump(), "random.json");
      PlanAndCheck(scenario, what);
    } catch (const InputError& e) {
      ADD_FAILURE() << what << "\n  " << e.what();
    }
  }
}

// A quarter circle and a gentler curve (two Bezier pieces) at constant speed: the speed from the
// unrounded stream over every 10-tick window stays within 0.1 % of L / T away from the ends.
TEST(PlanScenarios, ConstantSpeedIsConstant) {
  const Scenario scenario =
      ReadScenarioFile((fs::path(GLIDEPATH_SOURCE_DIR) / "host_sim/examples/arc_constant_speed.json").string());
  const Program program = PlanScenario(scenario);
  const double speed = program.moves[0].table->length() / program.moves[0].duration_s();
  Stream stream(program.blob, "arc.bin");
  std::vector<AxisSetpoint> out;
  std::vector<std::vector<double>> positions;  // units, per tick
  while (!stream.done()) {
    stream.Tick(out);
    positions.push_back({stream.ExactPosition(0) / 80, stream.ExactPosition(1) / 80});
  }
  double worst = 0;
  const std::size_t window = 10;
  for (std::size_t k = window; k + 2 * window < positions.size(); ++k) {
    double distance = 0;
    for (std::size_t i = k; i < k + window; ++i) {
      distance += std::hypot(positions[i + 1][0] - positions[i][0], positions[i + 1][1] - positions[i][1]);
    }
    const double v = distance / (window / 1000.0);
    worst = std::max(worst, std::fabs(v - speed) / speed);
  }
  EXPECT_LT(worst, 1e-3);
  std::printf("constant speed: worst 10-tick window %.3g %% off L/T\n", 100 * worst);
}

std::string SetpointsCsv(const Scenario& scenario, uint32_t tick_hz) {
  std::ostringstream csv;
  std::vector<std::string> names;
  for (const AxisSpec& axis : scenario.axes) names.push_back(axis.name);
  SetpointsCsvWriter writer(csv, names, tick_hz);
  PlanOptions options;
  options.tick_hz = tick_hz;
  options.observer = &writer;
  PlanScenario(scenario, options);
  writer.Finish();
  return csv.str();
}

std::vector<std::vector<long>> Rows(const std::string& csv) {
  std::vector<std::vector<long>> rows;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<long> row;
    std::istringstream cells(line);
    std::string cell;
    int column = 0;
    while (std::getline(cells, cell, ',')) {
      if (column++ != 1) row.push_back(std::stol(cell));  // skip time_s
    }
    rows.push_back(row);
  }
  return rows;
}

TEST(PlanScenarios, DeterministicAndRateIndependent) {
  const Scenario scenario =
      ReadScenarioFile((fs::path(GLIDEPATH_SOURCE_DIR) / "host_sim/examples/camera_slider.json").string());
  const std::string first = SetpointsCsv(scenario, 1000);
  EXPECT_EQ(first, SetpointsCsv(scenario, 1000));  // byte for byte
  const std::vector<std::vector<long>> slow = Rows(first), fast = Rows(SetpointsCsv(scenario, 2000));
  ASSERT_EQ(fast.size(), 2 * (slow.size() - 1) + 1);
  long worst = 0;
  for (std::size_t t = 0; t < slow.size(); ++t) {
    for (std::size_t a = 1; a < slow[t].size(); ++a) worst = std::max(worst, std::labs(slow[t][a] - fast[2 * t][a]));
  }
  EXPECT_LE(worst, 1);
}

}  // namespace
}  // namespace glidepath::host
