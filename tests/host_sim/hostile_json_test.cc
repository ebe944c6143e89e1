// Hostile JSON text: inputs the fuzzers found or that target the reader's costs, each refused
// with an InputError naming the file (and where it can, the pointer), in bounded time and memory.
#include <gtest/gtest.h>

#include <string>

#include "glidepath/host/scenario/json_input.h"
#include "glidepath/host/scenario/scenario.h"
#include "glidepath/common/input_error.h"

namespace glidepath::host {
namespace {

// The InputError that parsing `text` throws; fails the test when there is none.
InputError ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "hostile.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for: " << text.substr(0, 80);
  return InputError("", "", "");
}

std::string Nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(HostileJson, NumberBeyondDoubleRangeIsASyntaxError) {
  // Found by the scenario fuzzer: nlohmann throws out_of_range, not parse_error, for these.
  for (const char* number : {"1e400", "-1e400", "21e308"}) {
    const InputError e = ErrorOf(std::string("{\"tick_hz\": ") + number + "}");
    EXPECT_EQ(e.file(), "hostile.json");
    EXPECT_EQ(e.pointer(), "");
    EXPECT_NE(e.message().find("number overflow"), std::string::npos) << e.message();
  }
}

TEST(HostileJson, ControlCharactersInKeysAreEscapedInTheOneErrorLine) {
  // Found by the scenario fuzzer: a NUL in a key cut what() (a C string) short of the message.
  for (const char* key : {"poin\\u0000ts", "poin\\nts", "poin\\u001bts"}) {
    const InputError e = ErrorOf(std::string(R"({"tick_hz": 1000, "axes": [{"name": "x", "counts_per_unit": 10}],
      "moves": [{"path": {"type": "polyline", ")") + key + R"(": [[0], [3]]},
                 "profile": {"type": "constant", "duration_s": 1}}]})");
    const std::string what = e.what();
    EXPECT_NE(what.find(e.message()), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    for (const char c : what) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << what;
    EXPECT_TRUE(what.find("\\x00") != std::string::npos || what.find("\\n") != std::string::npos ||
                what.find("\\x1b") != std::string::npos)
        << what;
  }
}

TEST(HostileJson, DeepNestingIsRefusedAtTheFirstTooDeepValue) {
  // 200 000 levels used to cost gigabytes (each level kept its pointer); now it stops at level 64.
  // The root object is level 1 and /sim level 2, so the refused level 65 is /sim plus 63 "/0".
  const InputError e = ErrorOf("{\"sim\": " + Nested(200000) + "}");
  std::string expected = "/sim";
  for (std::size_t level = 1; level < kMaxJsonDepth; ++level) expected += "/0";
  EXPECT_EQ(e.pointer(), expected);
  EXPECT_NE(e.message().find("nested deeper than 64 levels"), std::string::npos) << e.message();

  const InputError top = ErrorOf(Nested(200000));
  // The root array is level 1 (pointer ""), so level 65, the one refused, is "/0" 64 times.
  std::string top_expected;
  for (std::size_t level = 1; level <= kMaxJsonDepth; ++level) top_expected += "/0";
  EXPECT_EQ(top.pointer(), top_expected);
}

TEST(HostileJson, NestingUpToTheLimitIsStillJson) {
  // kMaxJsonDepth levels parse; the error is then the scenario's own (sim is not an object).
  const InputError e = ErrorOf("{\"tick_hz\": 1000, \"axes\": [{\"name\": \"x\", \"counts_per_unit\": 1}],"
                               " \"moves\": [{\"path\": {\"type\": \"polyline\", \"points\": [[0], [1]]},"
                               " \"profile\": {\"type\": \"constant\", \"duration_s\": 1}}], \"sim\": " +
                               Nested(kMaxJsonDepth - 1) + "}");
  EXPECT_EQ(e.pointer(), "/sim");
  EXPECT_EQ(ParseJsonText(Nested(kMaxJsonDepth), "x.json").size(), 1u);
}

}  // namespace
}  // namespace glidepath::host
