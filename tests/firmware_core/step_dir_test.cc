// StepDirSink: pulse counts equal setpoint changes, direction before pulses, interleaving, failures.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include "glidepath/devices/step_dir.h"

namespace glidepath {
namespace {

// One event on a line, in the order the generator produced it.
struct Event {
  int line;  // 2*axis for step, 2*axis+1 for direction
  bool level;
};

class RecordingLine final : public DigitalOutput {
 public:
  RecordingLine(std::vector<Event>* log, int id) : log_(log), id_(id) {}
  Status Set(bool active) override {
    if (fail_after_ == 0) return Status::Unavailable();
    if (fail_after_ > 0) --fail_after_;
    log_->push_back({id_, active});
    return Status::Ok();
  }
  void FailAfter(int sets) { fail_after_ = sets; }

 private:
  std::vector<Event>* log_;
  int id_;
  int fail_after_ = -1;  // -1: never fail
};

// Replays the event log like a stepper driver: counts rising step edges in the direction level,
// and checks that no direction changes while a step is high. Feed() takes the events added since.
class Replayer {
 public:
  explicit Replayer(size_t axes) : position(axes, 0), step_(axes, false), up_(axes, false), dir_set_(axes, false) {}

  void Feed(const std::vector<Event>& log) {
    for (; next_ < log.size(); ++next_) {
      const Event& e = log[next_];
      const size_t axis = static_cast<size_t>(e.line / 2);
      if (e.line % 2 == 1) {
        if (step_[axis]) direction_changed_during_pulse = true;
        up_[axis] = e.level;
        dir_set_[axis] = true;
      } else {
        if (e.level && !step_[axis]) {
          if (!dir_set_[axis]) step_without_direction = true;
          position[axis] += up_[axis] ? 1 : -1;
        }
        step_[axis] = e.level;
      }
    }
  }

  std::vector<int64_t> position;
  bool direction_changed_during_pulse = false;
  bool step_without_direction = false;

 private:
  std::vector<bool> step_, up_, dir_set_;
  size_t next_ = 0;
};

Replayer Replay(const std::vector<Event>& log, size_t axes) {
  Replayer r(axes);
  r.Feed(log);
  return r;
}

struct Rig {
  explicit Rig(size_t axes) {
    for (size_t i = 0; i < axes; ++i) {
      lines.emplace_back(&log, static_cast<int>(2 * i));
      lines.emplace_back(&log, static_cast<int>(2 * i + 1));
    }
    for (size_t i = 0; i < axes; ++i) wiring.push_back({&lines[2 * i], &lines[2 * i + 1]});
  }
  std::vector<Event> log;
  std::vector<RecordingLine> lines;  // reserved up front: wiring points into it
  std::vector<StepDirLines> wiring;
};

Span<const AxisSetpoint> Of(const std::vector<AxisSetpoint>& v) { return {v.data(), v.size()}; }

TEST(StepDir, PulseCountEqualsSetpointChangeOnRandomStream) {
  constexpr size_t kAxes = 3;
  Rig rig(kAxes);
  StepDirSink<4> sink(Span<const StepDirLines>(rig.wiring.data(), rig.wiring.size()));
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int32_t> step(-40, 40);
  std::vector<AxisSetpoint> sp(kAxes);
  Replayer replay(kAxes);
  for (uint64_t tick = 0; tick < 2000; ++tick) {
    for (auto& a : sp) a.position += step(rng);
    ASSERT_TRUE(sink.Write(tick, Of(sp)).ok());
    replay.Feed(rig.log);
    const Replayer& r = replay;
    for (size_t i = 0; i < kAxes; ++i) {
      ASSERT_EQ(r.position[i], sp[i].position) << "axis " << i << " tick " << tick;
      ASSERT_EQ(sink.position(i), sp[i].position);
    }
    ASSERT_FALSE(r.direction_changed_during_pulse);
    ASSERT_FALSE(r.step_without_direction);
  }
}

TEST(StepDir, DirectionIsSetBeforeThePulsesAndOnlyWhenItChanges) {
  Rig rig(1);
  StepDirSink<1> sink(Span<const StepDirLines>(rig.wiring.data(), 1));
  std::vector<AxisSetpoint> sp(1);
  sp[0].position = 2;
  ASSERT_TRUE(sink.Write(0, Of(sp)).ok());
  sp[0].position = 3;
  ASSERT_TRUE(sink.Write(1, Of(sp)).ok());
  sp[0].position = 2;
  ASSERT_TRUE(sink.Write(2, Of(sp)).ok());
  const std::vector<Event> want = {{1, true}, {0, true}, {0, false}, {0, true}, {0, false},
                                   {0, true}, {0, false}, {1, false}, {0, true}, {0, false}};
  ASSERT_EQ(rig.log.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(rig.log[i].line, want[i].line) << i;
    EXPECT_EQ(rig.log[i].level, want[i].level) << i;
  }
}

TEST(StepDir, InterleavesAxesEvenlyOverTheBurst) {
  Rig rig(2);
  StepDirSink<2> sink(Span<const StepDirLines>(rig.wiring.data(), 2));
  std::vector<AxisSetpoint> sp(2);
  sp[0].position = 8;
  sp[1].position = -2;
  ASSERT_TRUE(sink.Write(0, Of(sp)).ok());
  // Axis 1's two pulses fall in different halves of axis 0's eight.
  std::vector<int> axis0_pulses_before_axis1;
  int axis0 = 0;
  for (const Event& e : rig.log) {
    if (e.line == 0 && e.level) ++axis0;
    if (e.line == 2 && e.level) axis0_pulses_before_axis1.push_back(axis0);
  }
  ASSERT_EQ(axis0_pulses_before_axis1.size(), 2u);
  EXPECT_LT(axis0_pulses_before_axis1[0], 5);
  EXPECT_GE(axis0_pulses_before_axis1[1], 5);
  EXPECT_EQ(sink.position(0), 8);
  EXPECT_EQ(sink.position(1), -2);
}

TEST(StepDir, FullRangeJumpIsExact) {
  Rig rig(1);
  StepDirSink<1> sink(Span<const StepDirLines>(rig.wiring.data(), 1));
  ASSERT_TRUE(sink.SetPosition(0, INT32_MAX - 5).ok());
  std::vector<AxisSetpoint> sp(1);
  sp[0].position = INT32_MAX;
  ASSERT_TRUE(sink.Write(0, Of(sp)).ok());
  EXPECT_EQ(sink.position(0), INT32_MAX);
  EXPECT_EQ(Replay(rig.log, 1).position[0], 5);
}

TEST(StepDir, FailedLineKeepsTheBooksExact) {
  Rig rig(1);
  StepDirSink<1> sink(Span<const StepDirLines>(rig.wiring.data(), 1));
  std::vector<AxisSetpoint> sp(1);
  sp[0].position = 10;
  rig.lines[0].FailAfter(7);  // the step line: 3 full pulses and one rising edge, then it fails
  EXPECT_EQ(sink.Write(0, Of(sp)), Status::Unavailable());
  EXPECT_EQ(sink.position(0), 4);
  rig.lines[0].FailAfter(-1);
  ASSERT_TRUE(sink.Write(1, Of(sp)).ok());
  EXPECT_EQ(sink.position(0), 10);
}

TEST(StepDir, FailedDirectionLineEmitsNoPulse) {
  Rig rig(1);
  StepDirSink<1> sink(Span<const StepDirLines>(rig.wiring.data(), 1));
  std::vector<AxisSetpoint> sp(1);
  sp[0].position = -3;
  rig.lines[1].FailAfter(0);
  EXPECT_EQ(sink.Write(0, Of(sp)), Status::Unavailable());
  EXPECT_EQ(sink.position(0), 0);
  EXPECT_TRUE(rig.log.empty());
  rig.lines[1].FailAfter(-1);
  ASSERT_TRUE(sink.Write(1, Of(sp)).ok());
  EXPECT_EQ(sink.position(0), -3);
  EXPECT_FALSE(Replay(rig.log, 1).step_without_direction);
}

TEST(StepDir, RejectsWrongAxisCountAndAxisIndex) {
  Rig rig(2);
  StepDirSink<2> sink(Span<const StepDirLines>(rig.wiring.data(), 2));
  std::vector<AxisSetpoint> sp(1);
  EXPECT_EQ(sink.Write(0, Of(sp)), Status::InvalidArgument());
  EXPECT_EQ(sink.SetPosition(2, 0), Status::OutOfRange());
  EXPECT_TRUE(rig.log.empty());
}

}  // namespace
}  // namespace glidepath
