// LengthReport's format and digits; the compare report's rows, JSON and aligned text.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "glidepath/host/arclength/methods.h"
#include "glidepath/host/arclength/reports.h"
#include "glidepath/host/geometry/builders.h"

namespace glidepath::host {
namespace {

std::vector<Path> TwoMoves() {
  return {MakeBezierPath(2, {{0, 0}, {1, 1}, {2, -1}, {3, 0}, {4, 1}, {5, 1}, {6, 0}}),
          MakePolylinePath(2, {{6, 0}, {6, 4}, {9, 8}})};
}

TEST(LengthReport, MovesPiecesAndTotalWithTwelveDigits) {
  const nlohmann::json report = LengthReport(TwoMoves());
  ASSERT_EQ(report["moves"].size(), 2u);
  const nlohmann::json& first = report["moves"][0];
  ASSERT_EQ(first["pieces"].size(), 2u);
  EXPECT_NEAR(first["pieces"][0].get<double>(), 3.274803959431881, 1e-14);
  EXPECT_NEAR(first["length"].get<double>(), QagsLength(TwoMoves()[0]).length, 1e-12);
  EXPECT_DOUBLE_EQ(report["moves"][1]["pieces"][1].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(report["moves"][1]["length"].get<double>(), 9.0);
  EXPECT_NEAR(report["total"].get<double>(), first["length"].get<double>() + 9.0, 1e-12);
  // Dumped, the numbers keep at least 12 significant digits.
  const std::string text = report.dump();
  EXPECT_NE(text.find("3.27480395943"), std::string::npos) << text;
  EXPECT_EQ(text.find("\"moves\":[{\"length\":"), 1u) << text;
}

TEST(CompareReport, EveryMethodAgainstQags) {
  CompareOptions options;
  options.counts_per_unit = {100.0, 100.0};
  options.tolerance_counts = 0.1;
  const CompareReport report = RunCompare(TwoMoves(), options);
  ASSERT_EQ(report.rows.size(), 5u);
  const char* names[] = {"forward differencing", "subdivision", "uniform Gauss", "adaptive Gauss",
                         "compact fixed-point table"};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(report.rows[k].method, names[k]);
  EXPECT_NEAR(report.reference_length, QagsLength(TwoMoves()[0]).length + 9.0, 1e-12);
  EXPECT_LT(std::fabs(report.rows[3].relative_error), 1e-12);  // adaptive Gauss
  EXPECT_LT(report.rows[0].relative_error, 0.0);               // chords: a lower bound
  EXPECT_LT(report.rows[0].relative_error, -1e-7);
  EXPECT_GT(std::fabs(report.rows[2].relative_error), 1e-6);   // 5-point Gauss, one rule per piece
  EXPECT_EQ(report.rows[0].evaluations, 257 * 4);
  EXPECT_EQ(report.rows[4].evaluations, 0);
  // The compact table's u lands within its tolerance along the path: 0.1 counts per axis at 100
  // counts per unit, at most sqrt(2) times that along a 2-axis path, relative to the shorter move.
  const double shorter = QagsLength(TwoMoves()[0]).length;
  EXPECT_LE(report.rows[4].relative_error, std::sqrt(2.0) * 0.1 / 100 / shorter);
  EXPECT_GT(report.rows[4].relative_error, 0.0);
  EXPECT_GT(report.compact.entries, 4u);
  EXPECT_LE(report.compact.max_position_error_counts, 0.1);

  const nlohmann::json json = CompareReportJson(report);
  ASSERT_EQ(json["methods"].size(), 5u);
  EXPECT_EQ(json["methods"][1]["method"], "subdivision");
  EXPECT_EQ(json["reference"]["method"], "GSL QAGS");
  EXPECT_EQ(json["compact_table"]["entries"].get<std::size_t>(), report.compact.entries);

  const std::string text = CompareReportText(report);
  std::istringstream lines(text);
  std::string header, line;
  std::getline(lines, header);
  const std::size_t length_column = header.find("length") + std::string("length").size();
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(line.size() >= length_column, true);
    EXPECT_EQ(line[length_column], ' ') << line;  // right-aligned under its header
  }
  EXPECT_NE(text.find("reference: GSL QAGS"), std::string::npos);
}

TEST(CompareReport, CountsPerUnitMustMatchTheAxes) {
  CompareOptions options;
  options.counts_per_unit = {100.0};
  EXPECT_THROW(RunCompare(TwoMoves(), options), std::invalid_argument);
}

}  // namespace
}  // namespace glidepath::host
