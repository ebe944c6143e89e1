// gcode/ blocks: words, comments, block numbers, checksums, % lines and bracket expressions, and
// every malformed line refused as FILE:LINE:COLUMN.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "glidepath/common/input_error.h"
#include "glidepath/host/gcode/block.h"

namespace glidepath::host {
namespace {

Block Parse(const std::string& text) { return ParseBlock(text, "p.ngc", 7); }

double ValueOf(const std::string& expression) {
  const Block block = Parse("X" + expression);
  EXPECT_EQ(block.words.size(), 1u) << expression;
  return block.words.empty() ? NAN : block.words[0].value;
}

TEST(GcodeBlock, SplitsWordsCaseInsensitivelyAroundCommentsAndNumbers) {
  const Block block = Parse("n20 g1 x-1.5 Y .5 (move to z3.;) z3. f 1200 ; rest");
  EXPECT_EQ(block.block_number, 20.0);
  ASSERT_EQ(block.words.size(), 5u);
  const char letters[] = {'G', 'X', 'Y', 'Z', 'F'};
  const double values[] = {1, -1.5, 0.5, 3, 1200};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(block.words[i].letter, letters[i]);
    EXPECT_EQ(block.words[i].value, values[i]);
  }
  EXPECT_EQ(block.words[1].column, 8);
  EXPECT_TRUE(block.semicolon_comment);
  EXPECT_FALSE(block.checksum);
  EXPECT_TRUE(Parse("%").percent);
  EXPECT_TRUE(Parse("  % program start").percent);
  EXPECT_TRUE(Parse("").words.empty());
  EXPECT_EQ(CodeTenths(90.1), 901);
  EXPECT_EQ(CodeTenths(1), 10);
  EXPECT_EQ(CodeTenths(1.25), std::nullopt);
}

TEST(GcodeBlock, ChecksumsAreTheXorOfTheBytesBeforeTheStar) {
  const std::string line = "N3 G1 X10";
  unsigned sum = 0;
  for (const char c : line) sum ^= static_cast<unsigned char>(c);
  EXPECT_TRUE(Parse(line + "*" + std::to_string(sum)).checksum);
  try {
    Parse(line + "*" + std::to_string(sum ^ 1));
    FAIL() << "a wrong checksum was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "p.ngc:7:10");
    EXPECT_NE(e.message().find("checksum"), std::string::npos);
  }
}

TEST(GcodeBlock, BracketExpressionsFollowLinuxCncsPrecedence) {
  EXPECT_DOUBLE_EQ(ValueOf("[1 + 2 * 3]"), 7);
  EXPECT_DOUBLE_EQ(ValueOf("[[1 + 2] * 3]"), 9);
  EXPECT_DOUBLE_EQ(ValueOf("[2 * 3 ** 2]"), 18);
  EXPECT_DOUBLE_EQ(ValueOf("[10 - 4 - 3]"), 3);
  EXPECT_DOUBLE_EQ(ValueOf("[12 / 4 / 3]"), 1);
  EXPECT_DOUBLE_EQ(ValueOf("[7 MOD 3]"), 1);
  EXPECT_DOUBLE_EQ(ValueOf("[-2 ** 2]"), 4);
  EXPECT_DOUBLE_EQ(ValueOf("[-[1.5]]"), -1.5);
  EXPECT_NEAR(ValueOf("[SIN[30]]"), 0.5, 1e-15);
  EXPECT_NEAR(ValueOf("[COS[60] + TAN[45]]"), 1.5, 1e-15);
  EXPECT_NEAR(ValueOf("[ATAN[1]/[1]]"), 45, 1e-13);
  EXPECT_NEAR(ValueOf("[ACOS[0] + ASIN[1]]"), 180, 1e-13);
  EXPECT_DOUBLE_EQ(ValueOf("[SQRT[16] + ABS[-2] + EXP[0] + LN[1]]"), 7);
  EXPECT_DOUBLE_EQ(ValueOf("[FIX[-1.5] + FUP[1.2] + ROUND[2.5]]"), 3);
  EXPECT_DOUBLE_EQ(ValueOf("[sqrt[4]]"), 2);
}

struct BadLine {
  const char* text;
  int column;
  const char* says;
};

TEST(GcodeBlock, MalformedLinesAreRefusedAtTheirColumn) {
  const std::vector<BadLine> cases = {
      {"G1 X#1", 5, "parameters"},
      {"#1 = 5", 1, "parameters"},
      {"o100 sub", 1, "O-word"},
      {"G1 X", 4, "no value"},
      {"G1 X1 (open", 7, "not closed"},
      {"G1 (a (b) c)", 7, "inside a comment"},
      {"G1 X1 $", 7, "unexpected character"},
      {"G1 X[1/0]", 7, "division by zero"},
      {"G1 X[SQRT[-1]]", 6, "undefined"},
      {"G1 X[FOO[1]]", 6, "unknown function"},
      {"G1 X[1 + 2", 5, "expected \"]\""},
      {"G1 X[ATAN[1]]", 13, "two arguments"},
      {"G1 X1 N5", 7, "must come first"},
      {"G1 X1 *", 7, "checksum"},
      {"G1 X1.2.3", 8, "unexpected character"},
  };
  for (const BadLine& c : cases) {
    try {
      Parse(c.text);
      ADD_FAILURE() << c.text << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "p.ngc:7:" + std::to_string(c.column)) << c.text << ": " << e.what();
      EXPECT_EQ(e.pointer(), "");
      EXPECT_NE(e.message().find(c.says), std::string::npos) << c.text << ": " << e.what();
    }
  }
  EXPECT_THROW(Parse(std::string(kMaxBlockLength + 1, ' ')), InputError);
}

}  // namespace
}  // namespace glidepath::host
