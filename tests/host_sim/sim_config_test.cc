// Tests of the scenario's "faults" and "sim" readers: the examples, the defaults, every bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "glidepath/host/scenario/json_input.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/host/sim/faults.h"
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/common/input_error.h"

namespace glidepath::host {
namespace {

SimProgram Slider() {
  SimProgram program;
  program.tick_hz = 1000;
  program.axes = {SimAxis{"slide", "mm", 80.0, 250.0, 1500.0}, SimAxis{"pan", "deg", 100.0, 90.0, 360.0},
                  SimAxis{"tilt/x", "deg", 100.0, 60.0, 240.0}};
  program.program_ticks = 10001;  // 10 s
  return program;
}

// The pointer of the InputError that parsing `sim` and `faults` throws, or "no error".
std::string ErrorPointer(const std::string& sim, const std::string& faults, std::string* message = nullptr,
                         SimProgram program = Slider()) {
  try {
    const nlohmann::json sim_json = nlohmann::json::parse(sim.empty() ? "null" : sim);
    const nlohmann::json faults_json = nlohmann::json::parse(faults.empty() ? "null" : faults);
    const PlantConfig plants = ParsePlantConfig(sim.empty() ? nullptr : &sim_json, "s.json", program);
    ParseFaults(faults.empty() ? nullptr : &faults_json, "s.json", program, plants);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "s.json");
    if (message != nullptr) *message = e.message();
    return e.pointer();
  }
  return "no error";
}

TEST(PlantConfig, DefaultsAreServosAt25HzAndUnlimited) {
  const PlantConfig plants = ParsePlantConfig(nullptr, "s.json", Slider());
  ASSERT_EQ(plants.axes.size(), 3u);
  for (const AxisPlant& p : plants.axes) {
    EXPECT_FALSE(p.stepper);
    EXPECT_EQ(p.servo.natural_hz, 25.0);
    EXPECT_EQ(p.servo.damping, 0.7);
    EXPECT_TRUE(std::isinf(p.servo.velocity_limit));
  }
}

TEST(PlantConfig, UnitsBecomeCountsAndOverridesApplyPerAxis) {
  const nlohmann::json sim = nlohmann::json::parse(R"({
    "servo": {"natural_hz": 30, "damping": 0.8, "v_limit": 100, "a_limit": 1000, "following_error_limit": 0.5},
    "stepper_axes": ["slide"], "stepper": {"max_step_hz": 40000},
    "axes": {"slide": {"max_step_hz": 30000}, "tilt/x": {"natural_hz": 12}}})");
  const PlantConfig plants = ParsePlantConfig(&sim, "s.json", Slider());
  EXPECT_TRUE(plants.axes[0].stepper);
  EXPECT_EQ(plants.axes[0].stepper_settings.max_step_hz, 30000.0);
  EXPECT_FALSE(plants.axes[1].stepper);
  EXPECT_EQ(plants.axes[1].servo.natural_hz, 30.0);
  EXPECT_EQ(plants.axes[1].servo.velocity_limit, 100.0 * 100.0);
  EXPECT_EQ(plants.axes[1].servo.acceleration_limit, 1000.0 * 100.0);
  EXPECT_EQ(plants.axes[1].servo.following_error_limit, 50.0);
  EXPECT_EQ(plants.axes[2].servo.natural_hz, 12.0);
  EXPECT_EQ(plants.axes[2].servo.damping, 0.8);
}

TEST(PlantConfig, BadSettingsNameTheirPointer) {
  EXPECT_EQ(ErrorPointer(R"([1])", ""), "/sim");
  EXPECT_EQ(ErrorPointer(R"({"servos": {}})", ""), "/sim/servos");
  EXPECT_EQ(ErrorPointer(R"({"servo": {"natural_hz": 0}})", ""), "/sim/servo/natural_hz");
  EXPECT_EQ(ErrorPointer(R"({"servo": {"damping": -1}})", ""), "/sim/servo/damping");
  EXPECT_EQ(ErrorPointer(R"({"servo": {"v_limit": "fast"}})", ""), "/sim/servo/v_limit");
  EXPECT_EQ(ErrorPointer(R"({"servo": {"gain": 3}})", ""), "/sim/servo/gain");
  EXPECT_EQ(ErrorPointer(R"({"stepper": {"max_step_hz": 0}})", ""), "/sim/stepper/max_step_hz");
  EXPECT_EQ(ErrorPointer(R"({"stepper_axes": "slide"})", ""), "/sim/stepper_axes");
  EXPECT_EQ(ErrorPointer(R"({"stepper_axes": ["slide", "dolly"]})", ""), "/sim/stepper_axes/1");
  EXPECT_EQ(ErrorPointer(R"({"stepper_axes": ["slide", "slide"]})", ""), "/sim/stepper_axes/1");
  EXPECT_EQ(ErrorPointer(R"({"stepper_axes": [3]})", ""), "/sim/stepper_axes/0");
  EXPECT_EQ(ErrorPointer(R"({"axes": []})", ""), "/sim/axes");
  EXPECT_EQ(ErrorPointer(R"({"axes": {"dolly": {}}})", ""), "/sim/axes/dolly");
  EXPECT_EQ(ErrorPointer(R"({"axes": {"tilt/x": {"natural_hz": -3}}})", ""), "/sim/axes/tilt~1x/natural_hz");
  std::string message;
  EXPECT_EQ(ErrorPointer(R"({"stepper_axes": ["slide"], "axes": {"slide": {"natural_hz": 3}}})", "", &message),
            "/sim/axes/slide/natural_hz");
}

TEST(PlantConfig, ALoopTooStiffToIntegrateIsRefusedAndTheStiffestAllowedStaysFinite) {
  std::string message;
  EXPECT_EQ(ErrorPointer(R"({"servo": {"natural_hz": 1e12}})", "", &message), "/sim/servo/natural_hz");
  EXPECT_NE(message.find("natural_hz 1e+12 with damping 0.7 is too stiff for the simulated drive at 1000 Hz: at "
                         "this damping natural_hz may be at most 4074.366543152521"),
            std::string::npos) << message;
  // Heavy damping makes a fast real pole: as stiff as a high natural frequency.
  EXPECT_EQ(ErrorPointer(R"({"servo": {"damping": 1e9}})", ""), "/sim/servo/damping");
  EXPECT_EQ(ErrorPointer(R"({"axes": {"pan": {"natural_hz": 5000}}})", ""), "/sim/axes/pan/natural_hz");
  EXPECT_EQ(ErrorPointer(R"({"servo": {"natural_hz": 4000}})", ""), "no error");

  // At the bound, under- and overdamped, a step of a million counts settles without inf or NaN.
  for (const double damping : {0.05, 0.7, 1.0, 5.0}) {
    ServoSettings settings;
    settings.damping = damping;
    settings.natural_hz = 1.0;
    double max_hz = 0.0;
    ServoIntegrable(settings, 1000, &max_hz);
    settings.natural_hz = max_hz * (1 - 1e-12);
    ASSERT_TRUE(ServoIntegrable(settings, 1000)) << damping;
    ServoPlant plant(settings, 1000);
    EXPECT_LE(plant.substeps(), kMaxServoSubsteps);
    plant.Reset(0.0);
    for (int tick = 0; tick < 3000; ++tick) {
      plant.AdvanceTick(1e6, 0.0);
      ASSERT_TRUE(std::isfinite(plant.position()) && std::isfinite(plant.velocity())) << damping << " " << tick;
    }
    EXPECT_NEAR(plant.position(), 1e6, 1.0) << damping;
  }
}

TEST(Faults, ReadsEveryTypeSortedByTime) {
  const nlohmann::json faults = nlohmann::json::parse(R"([
    {"at_s": 5, "type": "estop"},
    {"at_s": 1.5, "type": "starve", "duration_s": 0.25},
    {"at_s": 2, "type": "limit", "axis": "slide"},
    {"at_s": 3, "type": "drive_timeout", "axis": "pan"},
    {"at_s": 4, "type": "drive_error", "axis": "tilt/x", "message": "E.21"},
    {"at_s": 4, "type": "drive_error", "axis": "pan"}])");
  const SimProgram program = Slider();
  const std::vector<Fault> out = ParseFaults(&faults, "s.json", program, ParsePlantConfig(nullptr, "s.json", program));
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(out[0].type, FaultType::kStarve);
  EXPECT_EQ(out[0].at_tick, 1500u);
  EXPECT_EQ(out[0].duration_ticks, 250u);
  EXPECT_EQ(out[1].type, FaultType::kLimit);
  EXPECT_EQ(out[1].axis, 0);
  EXPECT_EQ(out[2].type, FaultType::kDriveTimeout);
  EXPECT_EQ(out[3].message, "E.21");
  EXPECT_EQ(out[4].message, "alarm");
  EXPECT_EQ(out[5].type, FaultType::kEstop);
  EXPECT_EQ(ParseFaults(nullptr, "s.json", program, ParsePlantConfig(nullptr, "s.json", program)).size(), 0u);
}

TEST(Faults, BadFaultsNameTheirPointer) {
  EXPECT_EQ(ErrorPointer("", R"({"at_s": 1})"), "/faults");
  EXPECT_EQ(ErrorPointer("", R"([3])"), "/faults/0");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1}])"), "/faults/0");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "fire"}])"), "/faults/0/type");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": 2}])"), "/faults/0/type");
  EXPECT_EQ(ErrorPointer("", R"([{"type": "estop"}])"), "/faults/0");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": -1, "type": "estop"}])"), "/faults/0/at_s");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": "soon", "type": "estop"}])"), "/faults/0/at_s");
  std::string message;
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 11, "type": "estop"}])", &message), "/faults/0/at_s");
  EXPECT_EQ(message, "11 s is after the program's end (10 s)");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "estop", "axis": "slide"}])"), "/faults/0/axis");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "limit"}])"), "/faults/0");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "limit", "axis": "dolly"}])"), "/faults/0/axis");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "drive_timeout", "axis": 0}])"), "/faults/0/axis");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "drive_timeout", "axis": "pan", "message": "x"}])"),
            "/faults/0/message");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "drive_error", "axis": "pan", "message": 7}])"),
            "/faults/0/message");
  EXPECT_EQ(ErrorPointer(R"({"stepper_axes": ["slide"]})", R"([{"at_s": 1, "type": "drive_error", "axis": "slide"}])",
                         &message),
            "/faults/0/axis");
  EXPECT_EQ(message, "axis \"slide\" is a stepper axis; drive faults apply to servo drives");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "starve"}])"), "/faults/0");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "starve", "duration_s": 0}])"), "/faults/0/duration_s");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 0, "type": "estop"}, {"at_s": 1, "type": "starve", "duration_s": 1, "axis": "pan"}])"),
            "/faults/1/axis");
  SimProgram no_a_max = Slider();
  no_a_max.axes[2].a_max.reset();
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "estop"}])", &message, no_a_max), "/faults/0/type");
  EXPECT_EQ(message, "a controlled stop needs a_max on every axis, and axis \"tilt/x\" has none");
  EXPECT_EQ(ErrorPointer("", R"([{"at_s": 1, "type": "starve", "duration_s": 1}])", nullptr, no_a_max), "no error");
}

TEST(Examples, AreValidScenariosWithValidSimSettings) {
  for (const char* name : {"camera_slider.json", "gantry_catmull_rom.json", "scurve_single_axis.json"}) {
    const std::string file = std::string(GLIDEPATH_SOURCE_DIR) + "/host_sim/examples/" + name;
    const Scenario scenario = ReadScenarioFile(file);
    SimProgram program;
    program.tick_hz = scenario.tick_hz;
    program.axes = SimAxesOf(scenario);
    ASSERT_TRUE(scenario.sim.has_value()) << name;
    const PlantConfig plants = ParsePlantConfig(&*scenario.sim, file, program);
    EXPECT_EQ(plants.axes.size(), scenario.axes.size());
    EXPECT_FALSE(scenario.faults.has_value()) << name;
  }
}

}  // namespace
}  // namespace glidepath::host
