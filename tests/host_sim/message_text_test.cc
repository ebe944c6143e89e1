// The helpers every message shares: JsonPointerAppend, MessageNumber, kQ32Scale.
#include "glidepath/common/message_text.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace glidepath {
namespace {

TEST(MessageNumber, SaysTinyAndCloseValuesAsTheyAre) {
  EXPECT_EQ(MessageNumber(0.25), "0.25");
  EXPECT_EQ(MessageNumber(1000), "1000");
  EXPECT_EQ(MessageNumber(-2.5), "-2.5");
  EXPECT_EQ(MessageNumber(0.0), "0");
  // %.6g said "1e-09" for both of the next two, and %f "0.000000" for every one of them.
  EXPECT_EQ(MessageNumber(1e-320), "1e-320");
  EXPECT_EQ(MessageNumber(1e-9), "1e-09");
  EXPECT_EQ(MessageNumber(1.0000001e-9), "1.0000001e-09");
  EXPECT_EQ(MessageNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(MessageNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(MessageNumber(-std::numeric_limits<double>::infinity()), "-inf");
  // Every finite double reads back as itself.
  for (double v : {std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                   -std::numeric_limits<double>::min(), 123456.78901234567, 2.0 / 3.0}) {
    EXPECT_EQ(std::strtod(MessageNumber(v).c_str(), nullptr), v) << MessageNumber(v);
  }
}

TEST(JsonPointerAppend, EscapesAsRfc6901Says) {
  EXPECT_EQ(JsonPointerAppend("", "a"), "/a");
  EXPECT_EQ(JsonPointerAppend("/axes", "a/b~c"), "/axes/a~1b~0c");
  EXPECT_EQ(JsonPointerAppend("/axes", std::size_t{7}), "/axes/7");
  EXPECT_EQ(JsonPointerAppend("/x", ""), "/x/");
  EXPECT_EQ(kQ32Scale, std::ldexp(1.0, 32));
}

}  // namespace
}  // namespace glidepath
