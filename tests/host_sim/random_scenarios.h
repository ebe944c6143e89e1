// Seeded random scenarios for the planner tests: every path and profile type, 1 to 6 axes,
// 100 Hz to 20 kHz, chained moves with dwells and trigger pulses, kept short (a few thousand
// ticks) so that 200 of them plan and certify in a few seconds.
#pragma once

#include <cmath>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

namespace glidepath::host::testing {

class RandomScenarios {
 public:
  explicit RandomScenarios(uint64_t seed) : rng_(seed) {}

  nlohmann::json Next(int index) {
    using nlohmann::json;
    const int axes = 1 + static_cast<int>(rng_() % 6);
    const int rates[] = {100, 250, 500, 1000, 2000, 4000, 8000, 12000, 20000};
    const int hz = rates[rng_() % 9];
    json scenario = {{"tick_hz", hz}, {"tolerance_counts", Pick({0.1, 0.25, 0.25, 0.4})}};
    json axis_list = json::array();
    for (int a = 0; a < axes; ++a) {
      axis_list.push_back({{"name", "a" + std::to_string(a)}, {"unit", "mm"},
                           {"counts_per_unit", Pick({1.0, 10.0, 80.0, 200.0, 1000.0})}});
    }
    scenario["axes"] = axis_list;
    // About 2000 ticks in all, whatever the rate.
    const double seconds = 2000.0 / hz;
    const int moves = 1 + static_cast<int>(rng_() % 3);
    std::vector<double> at(axes);
    for (double& x : at) x = Uniform(-50, 50);
    json move_list = json::array();
    for (int m = 0; m < moves; ++m) {
      json move = {{"path", RandomPath(axes, at, m + index)}, {"profile", RandomProfile(seconds / moves, m + index)}};
      if (rng_() % 3 == 0) {
        move["dwell_s"] = seconds / 20;
        if (rng_() % 2 == 0) move["trigger_pulse_s"] = seconds / 100;
      }
      move_list.push_back(move);
    }
    scenario["moves"] = move_list;
    return scenario;
  }

 private:
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double Pick(std::initializer_list<double> options) {
    return *(options.begin() + static_cast<std::ptrdiff_t>(rng_() % options.size()));
  }

  nlohmann::json Point(const std::vector<double>& p) { return nlohmann::json(p); }

  // A path from `at` (updated to its end): each type in turn, with random shapes.
  nlohmann::json RandomPath(int axes, std::vector<double>& at, int selector) {
    using nlohmann::json;
    auto step = [&]() {
      std::vector<double> next = at;
      for (double& x : next) x += Uniform(-40, 40);
      next[0] += 10;  // never a zero-length piece
      return next;
    };
    switch (selector % 4) {
      case 0: {  // bezier, 1 to 3 pieces
        json points = json::array({Point(at)});
        const int pieces = 1 + static_cast<int>(rng_() % 3);
        for (int i = 0; i < 3 * pieces; ++i) {
          at = step();
          points.push_back(Point(at));
        }
        return {{"type", "bezier"}, {"points", points}};
      }
      case 1: {  // catmull-rom through 2 to 5 points
        json points = json::array({Point(at)});
        const int n = 1 + static_cast<int>(rng_() % 4);
        for (int i = 0; i < n; ++i) {
          at = step();
          points.push_back(Point(at));
        }
        return {{"type", "catmull-rom"}, {"alpha", Pick({0.0, 0.5, 1.0})}, {"points", points}};
      }
      case 2: {  // polyline with corners
        json points = json::array({Point(at)});
        const int n = 1 + static_cast<int>(rng_() % 4);
        for (int i = 0; i < n; ++i) {
          at = step();
          points.push_back(Point(at));
        }
        return {{"type", "polyline"}, {"points", points}};
      }
      default: {  // cubic pieces in power basis, continuous
        json pieces = json::array();
        const int n = 1 + static_cast<int>(rng_() % 2);
        for (int i = 0; i < n; ++i) {
          std::vector<double> a(axes), b(axes), c(axes), d = at;
          for (int k = 0; k < axes; ++k) {
            a[k] = Uniform(-20, 20);
            b[k] = Uniform(-20, 20);
            c[k] = Uniform(-20, 20) + (k == 0 ? 30 : 0);
            at[k] = a[k] + b[k] + c[k] + d[k];
          }
          pieces.push_back({{"a", a}, {"b", b}, {"c", c}, {"d", d}});
        }
        return {{"type", "cubic"}, {"pieces", pieces}};
      }
    }
  }

  nlohmann::json RandomProfile(double seconds, int selector) {
    switch ((selector + static_cast<int>(rng_() % 6)) % 6) {
      case 0: return {{"type", "constant"}, {"duration_s", seconds}};
      case 1: {
        const double k1 = Uniform(0, 0.5), k2 = Uniform(0.5, 1);
        return {{"type", "ease"}, {"k1", k1}, {"k2", k2}, {"duration_s", seconds}};
      }
      case 2: {
        const double t1 = Uniform(0, 0.5), t2 = Uniform(0.5, 1);
        return {{"type", "accel"}, {"t1", t1}, {"t2", t2}, {"duration_s", seconds}};
      }
      case 3:
        return {{"type", "table"},
                {"points", {{0, 0}, {0.3, Uniform(0.05, 0.3)}, {0.7, Uniform(0.5, 0.9)}, {1, 1}}},
                {"duration_s", seconds}};
      case 4: {
        // Limits along the path that give roughly `seconds` for lengths of about 100 units.
        const double v = 150 / seconds;
        return {{"type", "trapezoid"}, {"v_max", v}, {"a_max", 4 * v / seconds}};
      }
      default: {
        const double v = 150 / seconds;
        return {{"type", "scurve"}, {"v_max", v}, {"a_max", 4 * v / seconds}, {"j_max", 40 * v / (seconds * seconds)}};
      }
    }
  }

  std::mt19937_64 rng_;
};

}  // namespace glidepath::host::testing
