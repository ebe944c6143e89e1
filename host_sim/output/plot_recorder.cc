// PlotRecorder: min/max buckets that merge pairwise as the run grows.
#include "glidepath/host/output/plot_recorder.h"

#include <algorithm>

#include "glidepath/base/assert.h"

namespace glidepath::host {

PlotRecorder::PlotRecorder(const SimProgram& program, size_t capacity)
    : axes_(program.axes.size()), tick_hz_(program.tick_hz), capacity_(capacity) {
  GLIDEPATH_ASSERT(capacity >= 2 && capacity % 2 == 0);
  buckets_.reserve(capacity);
  previous_feed_forward_.assign(axes_, 0.0);
  window_ = std::max<size_t>(1, program.tick_hz / 100);
  velocity_ring_.assign(axes_ * window_, 0.0);
  final_setpoint_.assign(axes_, 0.0);
  final_actual_.assign(axes_, 0.0);
}

void PlotRecorder::Row(const TraceRow& row) {
  GLIDEPATH_ASSERT(row.axis_count == axes_);
  const double hz = tick_hz_;
  double values[kDefaultMaxAxes][kPlotSeriesCount];
  for (size_t i = 0; i < axes_; ++i) {
    const TraceAxis& a = row.axes[i];
    values[i][kSetpointPosition] = a.setpoint;
    values[i][kActualPosition] = a.actual;
    values[i][kSetpointVelocity] = a.feed_forward * hz;
    values[i][kActualVelocity] = a.actual_velocity;
    values[i][kSetpointAcceleration] = ticks_ == 0 ? 0.0 : (a.feed_forward - previous_feed_forward_[i]) * hz * hz;
    double& oldest = velocity_ring_[i * window_ + ticks_ % window_];
    values[i][kActualAcceleration] = ticks_ < window_ ? 0.0 : (a.actual_velocity - oldest) * hz / window_;
    oldest = a.actual_velocity;
    values[i][kLoadPosition] = a.has_load ? a.load : a.actual;
    values[i][kLoadDeflection] = a.has_load ? a.load - a.actual : 0.0;
    previous_feed_forward_[i] = a.feed_forward;
    final_setpoint_[i] = a.setpoint;
    final_actual_[i] = a.actual;
  }
  const bool open = !buckets_.empty() && buckets_.back().last_tick + 1 == row.tick &&
                    row.tick - buckets_.back().first_tick < bucket_ticks_;
  if (!open) {
    if (buckets_.size() == capacity_) Merge();
    Bucket bucket;
    bucket.first_tick = row.tick;
    bucket.last_tick = row.tick;
    bucket.series.resize(axes_ * kPlotSeriesCount);
    for (size_t i = 0; i < axes_; ++i) {
      for (int s = 0; s < kPlotSeriesCount; ++s) {
        bucket.series[i * kPlotSeriesCount + s] = Range{values[i][s], values[i][s]};
      }
      bucket.path_setpoint.push_back(values[i][kSetpointPosition]);
      bucket.path_actual.push_back(values[i][kActualPosition]);
    }
    buckets_.push_back(std::move(bucket));
  } else {
    Bucket& bucket = buckets_.back();
    bucket.last_tick = row.tick;
    for (size_t i = 0; i < axes_; ++i) {
      for (int s = 0; s < kPlotSeriesCount; ++s) {
        Range& r = bucket.series[i * kPlotSeriesCount + s];
        r.min = std::min(r.min, values[i][s]);
        r.max = std::max(r.max, values[i][s]);
      }
    }
  }
  ++ticks_;
}

void PlotRecorder::Merge() {
  std::vector<Bucket> merged;
  merged.reserve(capacity_);
  for (size_t k = 0; k + 1 < buckets_.size(); k += 2) {
    Bucket b = std::move(buckets_[k]);
    const Bucket& next = buckets_[k + 1];
    b.last_tick = next.last_tick;
    for (size_t j = 0; j < b.series.size(); ++j) {
      b.series[j].min = std::min(b.series[j].min, next.series[j].min);
      b.series[j].max = std::max(b.series[j].max, next.series[j].max);
    }
    merged.push_back(std::move(b));
  }
  if (buckets_.size() % 2 == 1) merged.push_back(std::move(buckets_.back()));
  buckets_ = std::move(merged);
  bucket_ticks_ *= 2;
}

PathSpeedRecorder::PathSpeedRecorder(size_t capacity) : capacity_(capacity) {
  GLIDEPATH_ASSERT(capacity >= 2 && capacity % 2 == 0);
}

void PathSpeedRecorder::Join(PathSpeedPoint* into, const PathSpeedPoint& next) {
  into->v = std::max(into->v, next.v);
  into->v_limit = std::min(into->v_limit, next.v_limit);
}

void PathSpeedRecorder::Add(const std::vector<PathSpeedPoint>& points) {
  for (const PathSpeedPoint& p : points) {
    if (pending_count_ == 0) {
      pending_ = p;
    } else {
      Join(&pending_, p);
    }
    if (++pending_count_ < stride_) continue;
    if (points_.size() == capacity_) {
      for (size_t k = 0; 2 * k < points_.size(); ++k) {
        points_[k] = points_[2 * k];
        Join(&points_[k], points_[2 * k + 1]);
      }
      points_.resize(capacity_ / 2);
      stride_ *= 2;
      continue;  // pending_ goes on to the doubled stride
    }
    points_.push_back(pending_);
    pending_count_ = 0;
  }
}

std::vector<PathSpeedPoint> PathSpeedRecorder::Points() const {
  std::vector<PathSpeedPoint> out = points_;
  if (pending_count_ > 0) out.push_back(pending_);
  return out;
}

}  // namespace glidepath::host
