// GpioDriver against the libgpiod test double: requests, flags, pulses, inputs, errors.
#include <gtest/gtest.h>

#include <gpiod.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "fake_gpiod.h"
#include "glidepath/drivers/gpio/gpio_driver.h"
#include "glidepath/common/input_error.h"
#include "setpoint_script.h"

namespace glidepath::drivers::testing {
namespace {

const std::string kExampleMap = GLIDEPATH_SOURCE_DIR "/drivers/gpio/maps/camera_slider_pi.json";

// A clock that moves 100 ns whenever it is read (so busy waits end), and jumps when told.
struct TestClock {
  int64_t now = 1000000000;
  MonotonicNs Function() {
    return [this] { return now += 100; };
  }
};

class Gpio : public ::testing::Test {
 protected:
  void SetUp() override {
    fake_gpiod::Reset();
    fake_gpiod::AddChip("gpiochip0", "pinctrl-bcm2711", 58);
    fake_gpiod::SetClock([this] { return clock_.now; });
    // Inputs idle high through their pull-ups: not pressed, as active-low switches.
    for (unsigned line : {26u, 20u, 21u, 19u}) fake_gpiod::SetPhysical("gpiochip0", line, 1);
  }
  void TearDown() override { fake_gpiod::Reset(); }

  TestClock clock_;
};

int Flags(const std::vector<fake_gpiod::Request>& requests, unsigned offset) {
  for (const auto& r : requests) {
    if (r.offset == offset) return r.flags;
  }
  return -1;
}

int Type(const std::vector<fake_gpiod::Request>& requests, unsigned offset) {
  for (const auto& r : requests) {
    if (r.offset == offset) return r.request_type;
  }
  return -1;
}

TEST_F(Gpio, ExampleMapRequestsEveryLineWithItsDirectionAndFlags) {
  GpioDriver driver(LoadGpioMap(kExampleMap), clock_.Function());
  const auto requests = fake_gpiod::Requests();
  ASSERT_EQ(requests.size(), 3u * 3u + 1u + 2u + 1u + 1u);
  for (const auto& r : requests) {
    EXPECT_EQ(r.chip, "gpiochip0");
    EXPECT_EQ(r.consumer, "glidepath");
    EXPECT_EQ(r.default_value, 0);  // outputs start inactive
    EXPECT_TRUE(fake_gpiod::IsRequested("gpiochip0", r.offset));
  }
  constexpr int kOut = GPIOD_LINE_REQUEST_DIRECTION_OUTPUT, kIn = GPIOD_LINE_REQUEST_DIRECTION_INPUT;
  constexpr int kLow = GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW, kPullUp = GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
  for (unsigned step : {17u, 23u, 5u}) {
    EXPECT_EQ(Type(requests, step), kOut);
    EXPECT_EQ(Flags(requests, step), 0);
  }
  EXPECT_EQ(Flags(requests, 27), 0);
  EXPECT_EQ(Flags(requests, 6), kLow);  // tilt's direction is inverted
  for (unsigned enable : {22u, 25u, 12u}) {
    EXPECT_EQ(Type(requests, enable), kOut);
    EXPECT_EQ(Flags(requests, enable), kLow);
    EXPECT_EQ(fake_gpiod::Physical("gpiochip0", enable), 1);  // inactive = high: drivers off
  }
  for (unsigned input : {26u, 20u, 21u, 19u}) {
    EXPECT_EQ(Type(requests, input), kIn);
    EXPECT_EQ(Flags(requests, input), kLow | kPullUp);
  }
  EXPECT_EQ(Type(requests, 16), kOut);
  EXPECT_NE(driver.limit_min(0), nullptr);
  EXPECT_NE(driver.limit_max(0), nullptr);
  EXPECT_EQ(driver.limit_min(1), nullptr);
  EXPECT_NE(driver.home(1), nullptr);
  EXPECT_EQ(driver.home(0), nullptr);
  EXPECT_EQ(fake_gpiod::OpenChips(), 1);  // one handle per chip, shared by its lines
}

TEST_F(Gpio, LinesAreReleasedAndTheChipClosedAtTheEnd) {
  { GpioDriver driver(LoadGpioMap(kExampleMap), clock_.Function()); }
  for (const auto& r : fake_gpiod::Requests()) EXPECT_FALSE(fake_gpiod::IsRequested("gpiochip0", r.offset));
  EXPECT_EQ(fake_gpiod::OpenChips(), 0);
}

// Replays the recorded line events as three stepper drivers would see them: a step on each
// active (logical rising) edge of a step line, in the logical direction level.
struct StepperReplay {
  std::map<unsigned, size_t> step_axis = {{17, 0}, {23, 1}, {5, 2}};
  std::map<unsigned, size_t> dir_axis = {{27, 0}, {24, 1}, {6, 2}};
  std::vector<int64_t> position = std::vector<int64_t>(3, 0);
  std::vector<int> step_level = std::vector<int>(3, 0), up = std::vector<int>(3, 0);
  std::vector<int64_t> step_rise = std::vector<int64_t>(3, 0), step_fall = std::vector<int64_t>(3, -1000000);
  std::vector<int64_t> dir_change = std::vector<int64_t>(3, -1000000);
  int64_t shortest_high = INT64_MAX, shortest_low = INT64_MAX, shortest_setup = INT64_MAX;
  bool dir_changed_while_high = false;
  size_t next = 0;

  // Takes the events recorded since the last call.
  void Feed() {
    const std::vector<fake_gpiod::Event> events = fake_gpiod::EventsSince(next);
    next += events.size();
    for (const fake_gpiod::Event& e : events) {
      if (auto it = dir_axis.find(e.offset); it != dir_axis.end()) {
        const size_t a = it->second;
        if (step_level[a] != 0) dir_changed_while_high = true;
        if (e.logical != up[a]) dir_change[a] = e.time_ns;
        up[a] = e.logical;
      } else if (auto st = step_axis.find(e.offset); st != step_axis.end()) {
        const size_t a = st->second;
        if (e.logical == 1 && step_level[a] == 0) {
          position[a] += up[a] != 0 ? 1 : -1;
          shortest_low = std::min(shortest_low, e.time_ns - step_fall[a]);
          shortest_setup = std::min(shortest_setup, e.time_ns - dir_change[a]);
          step_rise[a] = e.time_ns;
        } else if (e.logical == 0 && step_level[a] == 1) {
          shortest_high = std::min(shortest_high, e.time_ns - step_rise[a]);
          step_fall[a] = e.time_ns;
        }
        step_level[a] = e.logical;
      }
    }
  }
};

TEST_F(Gpio, PulseCountsEqualTheSetpointChangesAndKeepTheirTiming) {
  GpioDriver driver(LoadGpioMap(kExampleMap), clock_.Function());
  ASSERT_TRUE(driver.EnableAll(true).ok());
  for (unsigned enable : {22u, 25u, 12u}) EXPECT_EQ(fake_gpiod::Physical("gpiochip0", enable), 0);

  SetpointStream stream = SmoothMove({0, 0, 0}, {1600, -900, 250}, 120, 0);
  const SetpointStream back = SmoothMove({1600, -900, 250}, {-300, 40, -1250}, 90, 3);
  stream.insert(stream.end(), back.begin(), back.end());
  StepperReplay replay;
  bool tilt_dir_inverted_seen = false;
  for (uint64_t t = 0; t < stream.size(); ++t) {
    ASSERT_TRUE(driver.steppers().Write(t, Span<const AxisSetpoint>(stream[t].data(), stream[t].size())).ok());
    replay.Feed();
    for (size_t a = 0; a < 3; ++a) {
      ASSERT_EQ(replay.position[a], stream[t][a].position) << "axis " << a << " tick " << t;
      ASSERT_EQ(driver.position(a), stream[t][a].position);
    }
    // tilt counts up with its (active-low) direction line physically low.
    if (replay.up[2] == 1) tilt_dir_inverted_seen |= fake_gpiod::Physical("gpiochip0", 6) == 0;
  }
  EXPECT_TRUE(tilt_dir_inverted_seen);
  EXPECT_FALSE(replay.dir_changed_while_high);
  EXPECT_GE(replay.shortest_high, 5000);   // step_pulse_us
  EXPECT_GE(replay.shortest_low, 5000);
  EXPECT_GE(replay.shortest_setup, 5000);  // direction_setup_us
}

TEST_F(Gpio, InputsAreActiveLowAndDebounced) {
  GpioDriver driver(LoadGpioMap(kExampleMap), clock_.Function());
  DigitalInput& estop = *driver.estop();
  Result<bool> level = estop.Read();
  ASSERT_TRUE(level.ok());
  EXPECT_FALSE(*level);  // high through the pull-up: not pressed

  fake_gpiod::SetPhysical("gpiochip0", 26, 0);  // pressed
  EXPECT_FALSE(*estop.Read());
  clock_.now += 1000000;
  EXPECT_FALSE(*estop.Read());  // 1 ms: still settling (debounce 2 ms)
  fake_gpiod::SetPhysical("gpiochip0", 26, 1);  // a bounce
  clock_.now += 500000;
  EXPECT_FALSE(*estop.Read());
  fake_gpiod::SetPhysical("gpiochip0", 26, 0);
  EXPECT_FALSE(*estop.Read());  // the 2 ms start again here
  clock_.now += 1900000;
  EXPECT_FALSE(*estop.Read());
  clock_.now += 200000;
  EXPECT_TRUE(*estop.Read());   // stable for 2.1 ms: pressed
  fake_gpiod::SetPhysical("gpiochip0", 26, 1);
  clock_.now += 2100000;
  EXPECT_TRUE(*estop.Read());   // the release is seen first here...
  clock_.now += 2100000;
  EXPECT_FALSE(*estop.Read());  // ...and counts once stable

  fake_gpiod::SetPhysical("gpiochip0", 20, 0);  // the slide sits on its min switch
  EXPECT_TRUE(*driver.limit_min(0)->Read());    // the first read is taken as it is
  EXPECT_FALSE(*driver.limit_max(0)->Read());
}

TEST_F(Gpio, CameraTriggerAndEnableLinesFollowTheirLogicalLevel) {
  GpioDriver driver(LoadGpioMap(kExampleMap), clock_.Function());
  ASSERT_TRUE(driver.camera_trigger()->Set(true).ok());
  EXPECT_EQ(fake_gpiod::Physical("gpiochip0", 16), 1);
  ASSERT_TRUE(driver.camera_trigger()->Set(false).ok());
  EXPECT_EQ(fake_gpiod::Physical("gpiochip0", 16), 0);
  ASSERT_TRUE(driver.enable(1)->Set(true).ok());
  EXPECT_EQ(fake_gpiod::Physical("gpiochip0", 25), 0);
}

TEST_F(Gpio, AFailingLineStopsTheTickWithTheLineNamedAndTheCountExact) {
  GpioDriver driver(LoadGpioMap(kExampleMap), clock_.Function());
  fake_gpiod::FailSetAfter("gpiochip0", 23, 5);  // pan's step: two pulses and a rising edge
  std::vector<AxisSetpoint> tick(3);
  tick[1].position = 10;
  EXPECT_EQ(driver.steppers().Write(0, Span<const AxisSetpoint>(tick.data(), 3)), Status::Unavailable());
  EXPECT_EQ(driver.last_error(), "GPIO line 23 of gpiochip0 (/axes/1/step): set: Input/output error");
  EXPECT_EQ(driver.position(1), 3);
}

std::string ErrorOf(const GpioMap& map, const MonotonicNs& clock) {
  try {
    GpioDriver driver(map, clock);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(Gpio, MissingChipMissingLineAndBusyLineAreClearErrors) {
  GpioMap map = LoadGpioMap(kExampleMap);
  map.file = "slider.json";

  fake_gpiod::Reset();
  EXPECT_EQ(ErrorOf(map, clock_.Function()),
            "slider.json: /chip: cannot open GPIO chip \"gpiochip0\": No such file or directory (give a name such "
            "as gpiochip0, a /dev path, a number or a label; `gpiodetect` lists them)");

  fake_gpiod::AddChip("gpiochip0", "pinctrl-rp1", 16);  // too few lines for offset 17
  EXPECT_EQ(ErrorOf(map, clock_.Function()),
            "slider.json: /axes/0/step/line: gpiochip0 has 16 lines (0..15): there is no line 17");
  EXPECT_EQ(fake_gpiod::OpenChips(), 0);

  fake_gpiod::Reset();
  fake_gpiod::AddChip("gpiochip0", "pinctrl-bcm2711", 58);
  fake_gpiod::SetBusy("gpiochip0", 23, "pigpio");
  EXPECT_EQ(ErrorOf(map, clock_.Function()), "slider.json: /axes/1/step: line 23 of gpiochip0 is busy (used by \"pigpio\")");
  // What was requested before the failure is released again.
  EXPECT_FALSE(fake_gpiod::IsRequested("gpiochip0", 17));
  EXPECT_EQ(fake_gpiod::OpenChips(), 0);

  // A chip by its label, for one line.
  fake_gpiod::Reset();
  fake_gpiod::AddChip("gpiochip0", "pinctrl-bcm2711", 58);
  fake_gpiod::AddChip("gpiochip1", "raspberrypi-exp-gpio", 8);
  map.camera_trigger->chip = "raspberrypi-exp-gpio";
  map.camera_trigger->offset = 3;
  GpioDriver driver(map, clock_.Function());
  EXPECT_TRUE(fake_gpiod::IsRequested("gpiochip1", 3));
  EXPECT_EQ(fake_gpiod::OpenChips(), 2);
}

}  // namespace
}  // namespace glidepath::drivers::testing
