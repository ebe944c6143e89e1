// PlotRecorder: a TraceSink that keeps, in bounded memory, what plot.svg draws of a run.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <vector>

#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/trace.h"

namespace glidepath::host {

// The quantities drawn per axis, in counts and seconds.
enum PlotSeries : int {
  kSetpointPosition,
  kActualPosition,
  kSetpointVelocity,  // the feed-forward, counts/s
  kActualVelocity,
  kSetpointAcceleration,  // its change per tick, counts/s^2
  kActualAcceleration,    // the change of the motor's velocity over the last 10 ms, per second
  kLoadPosition,          // the load on the axis's resonance (the motor's position without one)
  kLoadDeflection,        // load - motor (0 without a resonance)
  kPlotSeriesCount,
};

// Ticks are gathered in buckets of 2^k consecutive ticks; each bucket keeps every series's
// minimum and maximum (so that no spike disappears) and the positions of its first tick (for
// the path). When the buckets reach their capacity, neighbours merge and the bucket size
// doubles: memory stays bounded however long the run.
class PlotRecorder final : public TraceSink {
 public:
  struct Range {
    double min = 0.0;
    double max = 0.0;
  };
  struct Bucket {
    uint64_t first_tick = 0;
    uint64_t last_tick = 0;
    std::vector<Range> series;          // axis * kPlotSeriesCount + series
    std::vector<double> path_setpoint;  // per axis, at first_tick
    std::vector<double> path_actual;
  };

  PlotRecorder(const SimProgram& program, size_t capacity = 1024);

  void Row(const TraceRow& row) override;

  const std::vector<Bucket>& buckets() const { return buckets_; }
  uint64_t bucket_ticks() const { return bucket_ticks_; }
  // The last tick's positions, so that the path ends where the run did.
  const std::vector<double>& final_setpoint() const { return final_setpoint_; }
  const std::vector<double>& final_actual() const { return final_actual_; }
  uint64_t ticks() const { return ticks_; }

 private:
  void Merge();

  size_t axes_;
  uint32_t tick_hz_;
  size_t capacity_;
  uint64_t bucket_ticks_ = 1;
  uint64_t ticks_ = 0;
  std::vector<Bucket> buckets_;
  std::vector<double> previous_feed_forward_;
  // The motor velocities of the last `window_` ticks, per axis (a ring): the motor's
  // acceleration is drawn over 10 ms, as a scope's filter would, since tick by tick it is
  // dominated by the loop's answer to each whole-count step of the setpoints.
  size_t window_;
  std::vector<double> velocity_ring_;
  std::vector<double> final_setpoint_;
  std::vector<double> final_actual_;
};

// The speed panel's points (SimProgram::path_speed) gathered move by move as a program is planned,
// in bounded memory: every point up to `capacity` (such a panel is drawn exactly as from the held
// program); past it neighbours merge pairwise, as PlotRecorder's buckets do, and each kept point
// then stands for 2^k consecutive ones: the first one's time, their fastest speed and their
// tightest limit (the panel is some 1,200 pixels wide: a long program's panel keeps its peaks,
// its scale and the limit that binds, and loses only detail finer than a pixel).
class PathSpeedRecorder {
 public:
  explicit PathSpeedRecorder(size_t capacity = 32768);
  void Add(const std::vector<PathSpeedPoint>& points);
  std::vector<PathSpeedPoint> Points() const;

 private:
  static void Join(PathSpeedPoint* into, const PathSpeedPoint& next);

  size_t capacity_;
  uint64_t stride_ = 1;  // the points each kept one stands for
  std::vector<PathSpeedPoint> points_;
  PathSpeedPoint pending_;  // the next kept point, of pending_count_ < stride_ points so far
  uint64_t pending_count_ = 0;
};

}  // namespace glidepath::host
