// planner/ memory flat in the program length: a generated program pulled move by move
// (PlanMoves over a MoveSource), its plan written to a sink and its moves dropped once certified,
// plans 10 times the moves in about the same peak RSS, and gives what PlanScenario gives for the
// same moves held in a scenario.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "glidepath/host/scenario/move_source.h"
#include "glidepath/host/planner/plan_encoding.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/plan/crc32.h"

namespace glidepath::host {
namespace {

using nlohmann::json;

// The machine: three axes in mm, as optimal_bench's.
json MachineJson() {
  json axes = json::array();
  for (const char* name : {"x", "y", "z"}) {
    axes.push_back({{"name", name}, {"unit", "mm"}, {"counts_per_unit", 1000}, {"v_max", 200}, {"a_max", 2000}});
  }
  return json{{"tick_hz", 1000}, {"axes", axes}};
}

// `count` one-segment "optimal" moves of 0.02 to 2 mm in random directions (a fixed seed), one
// flowing run that stops at each corner, made as they are asked for: a program never held whole.
class GeneratedChain final : public MoveSource {
 public:
  explicit GeneratedChain(std::size_t count) : count_(count) {}

  std::optional<MoveSpec> Next() override {
    if (next_ == count_) return std::nullopt;
    const json move = MoveJson();
    const std::string pointer = "/moves/" + std::to_string(next_++);
    return ParseMove(move, "generated.json", pointer, 3, 1000);
  }

  json MoveJson() {
    const double length = 0.02 + 1.98 * Uniform();
    const double z = 2 * Uniform() - 1, angle = 2 * M_PI * Uniform(), r = std::sqrt(1 - z * z);
    const double to[3] = {at_[0] + length * r * std::cos(angle), at_[1] + length * r * std::sin(angle),
                          at_[2] + length * z};
    json move = {{"path", {{"type", "polyline"}, {"points", {{at_[0], at_[1], at_[2]}, {to[0], to[1], to[2]}}}}},
                 {"profile", {{"type", "optimal"}}}};
    for (int a = 0; a < 3; ++a) at_[a] = to[a];
    return move;
  }

 private:
  double Uniform() {
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state_ >> 11) / 9007199254740992.0;
  }
  std::size_t count_, next_ = 0;
  uint64_t state_ = 424242;
  double at_[3] = {0, 0, 0};
};

// A plan's bytes counted and checksummed, not held.
class CountingSink final : public PlanBytesSink {
 public:
  void Append(const uint8_t*, std::size_t size) override { bytes += size; }
  void RewriteHeader(const std::vector<uint8_t>&) override {}
  uint64_t bytes = 0;
};

Scenario Head() { return ParseMachineScenario(MachineJson().dump(), "generated.json", std::nullopt, nullptr); }

// Plans `count` generated moves as glidepath plan does (nothing held), in a child process.
// Returns the child's peak RSS in KiB (-1 when the plan failed).
long PeakRssOfPlanning(std::size_t count) {
  const pid_t child = fork();
  if (child == 0) {
    int code = 1;
    try {
      GeneratedChain moves(count);
      CountingSink sink;
      PlanOptions options;
      options.plan_sink = &sink;
      options.keep_moves = false;
      std::size_t rows = 0;
      options.on_move = [&rows](const Program&, const PlannedMove&) { ++rows; };
      const Program program = PlanMoves(Head(), moves, options);
      code = program.moves.empty() && rows == program.move_count && sink.bytes == program.plan_bytes ? 0 : 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "flat_memory_test: %s\n", e.what());
    }
    _exit(code);
  }
  int status = 0;
  rusage usage{};
  if (child < 0 || wait4(child, &status, 0, &usage) != child) return -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return usage.ru_maxrss;
}

TEST(FlatMemory, PulledMovesPlanAsAScenarioInMemoryDoes) {
  constexpr std::size_t kMoves = 400;  // several look-ahead windows (64 corners each)
  GeneratedChain pulled(kMoves), for_scenario(kMoves);
  json whole = MachineJson();
  whole["moves"] = json::array();
  for (std::size_t k = 0; k < kMoves; ++k) whole["moves"].push_back(for_scenario.MoveJson());
  const Program held = PlanScenario(ParseScenario(whole.dump(), "generated.json"));

  PlanBytesInMemory bytes;
  PlanOptions options;
  options.plan_sink = &bytes;
  options.keep_moves = false;
  std::vector<double> deviations;
  options.on_move = [&](const Program&, const PlannedMove& move) { deviations.push_back(move.max_deviation_counts); };
  const Program streamed = PlanMoves(Head(), pulled, options);

  ASSERT_GT(held.moves.size(), 3u) << "the run should take several windows";
  EXPECT_TRUE(streamed.moves.empty());
  EXPECT_TRUE(streamed.blob.empty());
  EXPECT_EQ(streamed.move_count, held.moves.size());
  EXPECT_EQ(bytes.bytes, held.blob);
  EXPECT_EQ(streamed.plan_bytes, held.blob.size());
  EXPECT_EQ(streamed.last_tick, held.last_tick);
  EXPECT_EQ(streamed.certification.stream_fnv1a64, held.certification.stream_fnv1a64);
  EXPECT_EQ(streamed.certification.max_deviation_counts, held.certification.max_deviation_counts);
  EXPECT_EQ(streamed.notes, held.notes);
  ASSERT_EQ(deviations.size(), held.moves.size());
  for (std::size_t m = 0; m < deviations.size(); ++m) EXPECT_EQ(deviations[m], held.moves[m].max_deviation_counts) << m;
}

TEST(FlatMemory, TenTimesTheMovesPlanInTheSamePeakRss) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan keeps freed blocks resident in its quarantine, so peak RSS grows whatever the planner
  // holds; the release and aarch64 builds check the bound.
  GTEST_SKIP() << "peak RSS means nothing under AddressSanitizer";
#endif
  const long small = PeakRssOfPlanning(1000);
  const long large = PeakRssOfPlanning(10000);
  ASSERT_GT(small, 0) << "the plan of 1,000 moves failed";
  ASSERT_GT(large, 0) << "the plan of 10,000 moves failed";
  std::printf("  peak RSS: 1,000 moves %ld KiB, 10,000 moves %ld KiB\n", small, large);
  // With the moves held (keep_moves true) the 9,000 more cost 15 MiB here (10,304 -> 25,328 KiB).
  EXPECT_LT(large - small, 2048) << "KiB of growth";
}

}  // namespace
}  // namespace glidepath::host
