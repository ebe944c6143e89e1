// Scripted setpoint streams: the smooth move, playing a stream, and its decimated image.
#include "setpoint_script.h"

#include <cmath>

namespace glidepath::drivers::testing {

SetpointStream SmoothMove(const std::vector<int32_t>& start, const std::vector<int32_t>& target,
                          uint64_t move_ticks, uint64_t hold_ticks) {
  SetpointStream stream;
  std::vector<int32_t> previous = start;
  for (uint64_t t = 0; t <= move_ticks + hold_ticks; ++t) {
    const double phase = t >= move_ticks ? 1.0 : static_cast<double>(t) / static_cast<double>(move_ticks);
    const double blend = 0.5 - 0.5 * std::cos(M_PI * phase);
    std::vector<AxisSetpoint> tick(start.size());
    for (size_t i = 0; i < start.size(); ++i) {
      const double p = start[i] + blend * (static_cast<double>(target[i]) - start[i]);
      tick[i].position = static_cast<int32_t>(std::lround(p));
      tick[i].velocity = VelocityQ16_16::FromRaw((tick[i].position - previous[i]) * 65536);
      previous[i] = tick[i].position;
    }
    stream.push_back(tick);
  }
  return stream;
}

StreamOutcome Play(SetpointSink& sink, const SetpointStream& stream) {
  StreamOutcome out;
  for (uint64_t t = 0; t < stream.size(); ++t) {
    const std::vector<AxisSetpoint>& tick = stream[t];
    out.status = sink.Write(t, Span<const AxisSetpoint>(tick.data(), tick.size()));
    if (!out.status.ok()) return out;
    ++out.ticks_accepted;
  }
  return out;
}

std::vector<int32_t> Decimated(const SetpointStream& stream, size_t axis, uint32_t n, uint64_t ticks,
                               bool finished) {
  std::vector<int32_t> out;
  for (uint64_t t = 0; t < ticks; ++t) {
    if (t % n == 0) out.push_back(stream[t][axis].position);
  }
  if (finished && ticks > 0 && (ticks - 1) % n != 0) out.push_back(stream[ticks - 1][axis].position);
  return out;
}

}  // namespace glidepath::drivers::testing
