// The compact table: the core's integer lookup and curve evaluation within the tolerance at
// 10,000 random s, on every path type, cusps and zero-speed ends included; ToCoreCurve's joins.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "glidepath/arclength/arc_table.h"
#include "glidepath/curve/curve.h"
#include "glidepath/host/arclength/compact_table.h"
#include "glidepath/host/geometry/builders.h"
#include "glidepath/host/geometry/speed_minima.h"
#include "random_paths.h"

namespace glidepath::host {
namespace {

constexpr double kOneQ30 = 1073741824.0;
constexpr double kOneQ32 = 4294967296.0;

struct Built {
  ArcLengthTable table;
  std::vector<double> counts_per_unit;
  CoreCurve curve;
  CompactArcTable compact;
};

Built BuildFor(const Path& path, double counts_per_unit, double tolerance) {
  Built b{ArcLengthTable(path), std::vector<double>(path.axis_count(), counts_per_unit), {}, {}};
  b.curve = ToCoreCurve(path, b.counts_per_unit);
  CompactTableOptions options;
  options.tolerance_counts = tolerance;
  b.compact = BuildCompactArcTable(b.table, b.curve, b.counts_per_unit, options);
  return b;
}

// The worst axis error in counts over `samples` random s, through the core's ArcTable and Curve.
double RandomSError(const Built& b, int samples, std::uint32_t seed, bool with_hint) {
  const Result<ArcTable> table = ArcTable::Create({b.compact.spans.data(), b.compact.spans.size()},
                                                  {b.compact.entries.data(), b.compact.entries.size()},
                                                  b.curve.desc.piece_count);
  EXPECT_TRUE(table.ok());
  const Result<Curve> curve = Curve::Create(b.curve.desc, {b.curve.coeffs.data(), b.curve.coeffs.size()});
  EXPECT_TRUE(curve.ok());
  std::mt19937 rng(seed);
  std::vector<std::int32_t> s(samples);
  for (auto& x : s) x = static_cast<std::int32_t>(rng() % ((1u << 30) + 1));
  if (with_hint) std::sort(s.begin(), s.end());  // streaming: s only grows
  std::uint32_t hint = 0;
  double worst = 0.0;
  for (std::int32_t x : s) {
    const Result<ArcPoint> p = with_hint ? table->Lookup(UnitQ2_30::FromRaw(x), &hint) : table->Lookup(UnitQ2_30::FromRaw(x));
    EXPECT_TRUE(p.ok());
    PositionQ32_32 position[8];
    EXPECT_EQ(curve->Position(p->piece, p->u, position), Status::Ok());
    const Point exact = b.table.path().Position(b.table.ParamAt(x / kOneQ30 * b.table.length()));
    for (std::uint32_t i = 0; i < b.curve.desc.axis_count; ++i) {
      worst = std::max(worst, std::fabs(static_cast<double>(position[i].raw()) / kOneQ32 - exact[i] * b.counts_per_unit[i]));
    }
  }
  return worst;
}

void ExpectWithinTolerance(const char* name, const Path& path, double counts_per_unit, double tolerance) {
  const Built b = BuildFor(path, counts_per_unit, tolerance);
  const double random_error = RandomSError(b, 10000, 31, false);
  const double streamed_error = RandomSError(b, 2000, 32, true);
  std::printf("  %-22s length %9.1f counts, %3zu spans, %4zu entries: verified %.4f, 10,000 random s %.4f (tolerance %.3f)\n",
              name, b.table.length() * counts_per_unit, b.compact.spans.size(), b.compact.entries.size(),
              b.compact.max_error_counts, random_error, tolerance);
  EXPECT_LE(b.compact.max_error_counts, tolerance) << name;
  EXPECT_LE(random_error, tolerance) << name;
  EXPECT_LE(streamed_error, tolerance) << name;
  EXPECT_GT(b.compact.samples, b.compact.entries.size()) << name;
}

TEST(CompactTable, EveryPathTypeWithinToleranceAtRandomS) {
  ExpectWithinTolerance("S-curve bezier", MakeBezierPath(2, {{0, 0}, {100, 100}, {200, -100}, {300, 0}}), 80, 0.25);
  ExpectWithinTolerance("S-curve, tight", MakeBezierPath(2, {{0, 0}, {100, 100}, {200, -100}, {300, 0}}), 80, 0.01);
  ExpectWithinTolerance("catmull-rom 3 axes",
                        MakeCatmullRomPath(3, {{0, 0, 0}, {100, 30, 10}, {120, 90, 40}, {200, 100, 20}, {300, 0, 0}}),
                        80, 0.1);
  ExpectWithinTolerance("uniform catmull-rom",
                        MakeCatmullRomPath(2, {{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 0.0), 400, 0.05);
  ExpectWithinTolerance("polyline with corners", MakePolylinePath(2, {{0, 0}, {1000, 0}, {1000, 500}, {0, 0}}), 80, 0.25);
  ExpectWithinTolerance("bezier, still start", MakeBezierPath(2, {{0, 0}, {0, 0}, {100, 200}, {300, 100}}), 80, 0.05);
  std::mt19937_64 rng(33);
  const Path cusp(2, {testing::CuspPiece(rng, 2, 100.0)});
  double slowest = INFINITY;
  for (double u : InteriorSpeedMinima(cusp.piece(0), 2)) slowest = std::min(slowest, cusp.Speed({0, u}));
  ASSERT_LT(slowest, 1e-9);  // a true cusp: the speed vanishes
  ExpectWithinTolerance("interior cusp", cusp, 80, 0.1);
  ExpectWithinTolerance("retraced line", Path(1, {testing::RandomPiece(rng, 1, testing::PieceKind::kBackAndForthLine)}),
                        1000, 0.1);
}

TEST(CompactTable, RandomChainsWithinTolerance) {
  std::mt19937_64 rng(34);
  for (int chain = 0; chain < 12; ++chain) {
    const Path path = testing::RandomChain(rng, 1 + static_cast<int>(rng() % 6), 3);
    const Built b = BuildFor(path, 200.0, 0.1);
    EXPECT_LE(b.compact.max_error_counts, 0.1);
    EXPECT_LE(RandomSError(b, 1000, 35 + chain, false), 0.1) << "chain " << chain;
  }
}

TEST(CompactTable, SlopesFollowTheCurve) {
  // Away from zero speed, the interpolant's du/ds is close to L / |C'(u)|.
  const Path path = MakeCatmullRomPath(2, {{0, 0}, {100, 30}, {150, 120}, {300, 100}});
  const Built b = BuildFor(path, 80, 0.05);
  const ArcTable table = *ArcTable::Create({b.compact.spans.data(), b.compact.spans.size()},
                                           {b.compact.entries.data(), b.compact.entries.size()}, 3);
  std::mt19937 rng(36);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const ArcPoint p = *table.Lookup(UnitQ2_30::FromRaw(static_cast<std::int32_t>(rng() % ((1u << 30) + 1))));
    const double expected = b.table.length() / path.Speed({p.piece, p.u.raw() / kOneQ30});
    worst = std::max(worst, std::fabs(static_cast<double>(p.du_ds.raw()) / kOneQ32 / expected - 1.0));
  }
  EXPECT_LT(worst, 0.02);
}

TEST(CompactTable, TighterToleranceNeedsMoreEntries) {
  const Path path = MakeBezierPath(2, {{0, 0}, {100, 100}, {200, -100}, {300, 0}});
  std::size_t previous = 0;
  for (double tolerance : {1.0, 0.25, 0.05, 0.01, 0.002}) {
    const std::size_t entries = BuildFor(path, 80, tolerance).compact.entries.size();
    EXPECT_GE(entries, previous) << tolerance;
    previous = entries;
  }
  EXPECT_GT(previous, 20u);
}

TEST(CoreCurveConversion, PiecesMeetBitForBitAndRangeIsChecked) {
  const Path path = MakeCatmullRomPath(2, {{0.1, 0.2}, {10.3, 3.7}, {12.9, 9.1}, {20.05, 10.3}});
  const CoreCurve curve = ToCoreCurve(path, {80.0, 123.4});
  const Curve core = *Curve::Create(curve.desc, {curve.coeffs.data(), curve.coeffs.size()});
  for (std::uint32_t p = 0; p + 1 < core.piece_count(); ++p) {
    PositionQ32_32 end[2], start[2];
    ASSERT_EQ(core.Position(p, UnitQ2_30::FromRaw(1 << 30), end), Status::Ok());
    ASSERT_EQ(core.Position(p + 1, UnitQ2_30::FromRaw(0), start), Status::Ok());
    EXPECT_EQ(end[0], start[0]);
    EXPECT_EQ(end[1], start[1]);
  }
  PositionQ32_32 mid[2];
  ASSERT_EQ(core.Position(1, UnitQ2_30::FromRaw(1 << 29), mid), Status::Ok());
  const Point exact = path.Position({1, 0.5});
  EXPECT_NEAR(static_cast<double>(mid[1].raw()) / kOneQ32, exact[1] * 123.4, 1e-6);
  // 30 m at 80 counts/mm is 2.4e6 counts: fine; at 1e6 counts/mm it leaves the int32 range.
  const Path long_line = MakePolylinePath(1, {{0}, {30000}});
  EXPECT_NO_THROW(ToCoreCurve(long_line, {80.0}));
  EXPECT_THROW(ToCoreCurve(long_line, {1e6}), std::range_error);
  EXPECT_THROW(ToCoreCurve(long_line, {0.0}), std::invalid_argument);
  EXPECT_THROW(ToCoreCurve(long_line, {1.0, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace glidepath::host
