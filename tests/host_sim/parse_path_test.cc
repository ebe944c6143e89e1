// ParsePath: every path type read correctly, every bad input named by its JSON pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "glidepath/host/geometry/builders.h"
#include "glidepath/host/geometry/parse_path.h"
#include "glidepath/common/input_error.h"

namespace glidepath::host {
namespace {

using nlohmann::json;

const std::string kFile = "scenario.json";
const std::string kAt = "/moves/2/path";

// Parses `text` and returns the InputError's pointer and message; fails the test if none is thrown.
std::pair<std::string, std::string> ErrorOf(const json& j, int axes = 2) {
  try {
    ParsePath(j, kFile, kAt, axes);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_NE(std::string(e.what()).find(kFile + ": " + e.pointer() + ": "), std::string::npos) << e.what();
    return {e.pointer(), e.message()};
  }
  ADD_FAILURE() << "no InputError for " << j.dump();
  return {};
}

void ExpectError(const std::string& text, const std::string& pointer, const std::string& words, int axes = 2) {
  const auto [at, message] = ErrorOf(json::parse(text), axes);
  EXPECT_EQ(at, pointer) << text << " -> " << message;
  EXPECT_NE(message.find(words), std::string::npos) << text << " -> " << message;
}

TEST(ParsePath, ReadsBezier) {
  const Path path = ParsePath(json::parse(R"({"type": "bezier", "points": [[0,0],[1,1],[2,-1],[3,0],[4,1],[5,1],[6,0]]})"),
                              kFile, kAt, 2);
  ASSERT_EQ(path.piece_count(), 2u);
  EXPECT_EQ(path.axis_count(), 2);
  const Point mid = path.Position({0, 0.5});
  EXPECT_DOUBLE_EQ(mid[0], 1.5);
  EXPECT_DOUBLE_EQ(mid[1], 0.0);
  EXPECT_DOUBLE_EQ(path.End()[0], 6.0);
}

TEST(ParsePath, ReadsCubicAsPowerBasis) {
  const Path path = ParsePath(json::parse(R"({"type": "cubic", "pieces": [
      {"a": [1], "b": [0], "c": [2], "d": [5]}, {"a": [0], "b": [0], "c": [-1], "d": [8]}]})"),
                              kFile, kAt, 1);
  ASSERT_EQ(path.piece_count(), 2u);
  EXPECT_DOUBLE_EQ(path.Position({0, 0.5})[0], 0.125 + 1.0 + 5.0);
  EXPECT_DOUBLE_EQ(path.End()[0], 7.0);
}

TEST(ParsePath, ReadsCatmullRomWithAlphaAndPolyline) {
  const Path cr = ParsePath(json::parse(R"({"type": "catmull-rom", "alpha": 1, "points": [[0,0,0],[1,2,0],[3,3,1]]})"),
                            kFile, kAt, 3);
  EXPECT_EQ(cr.piece_count(), 2u);
  EXPECT_NEAR(cr.Position({1, 0.0})[1], 2.0, 1e-15);
  const Path line = ParsePath(json::parse(R"({"type": "polyline", "points": [[0],[2],[1]]})"), kFile, kAt, 1);
  EXPECT_EQ(line.piece_count(), 2u);
  EXPECT_DOUBLE_EQ(line.Position({1, 0.5})[0], 1.5);
}

TEST(ParsePath, RejectsWrongTypes) {
  ExpectError(R"([1, 2])", kAt, "must be an object");
  ExpectError(R"({"points": [[0,0],[1,1]]})", kAt, "missing key \"type\"");
  ExpectError(R"({"type": 3, "points": []})", kAt + "/type", "must be a string");
  ExpectError(R"({"type": "spline", "points": [[0,0],[1,1]]})", kAt + "/type", "unknown path type \"spline\"");
  ExpectError(R"({"type": "polyline"})", kAt, "missing key \"points\"");
  ExpectError(R"({"type": "polyline", "points": {"x": 1}})", kAt + "/points", "must be an array of points");
  ExpectError(R"({"type": "polyline", "points": [[0,0], 7]})", kAt + "/points/1", "must be an array of numbers");
  ExpectError(R"({"type": "polyline", "points": [[0,0], [1,"2"]]})", kAt + "/points/1/1", "must be a number");
  ExpectError(R"({"type": "polyline", "points": [[0,0], [1,null]]})", kAt + "/points/1/1", "must be a number");
  ExpectError(R"({"type": "catmull-rom", "alpha": "half", "points": [[0,0],[1,1]]})", kAt + "/alpha", "must be a number");
  ExpectError(R"({"type": "cubic", "pieces": {}})", kAt + "/pieces", "must be an array of pieces");
  ExpectError(R"({"type": "cubic", "pieces": [[1]]})", kAt + "/pieces/0", "must be an object");
  ExpectError(R"({"type": "cubic", "pieces": [{"a": 1, "b": [0,0], "c": [1,0], "d": [0,0]}]})", kAt + "/pieces/0/a",
              "must be an array of numbers");
}

TEST(ParsePath, RejectsUnknownAndMissingKeys) {
  ExpectError(R"({"type": "bezier", "points": [[0,0],[1,1],[2,1],[3,0]], "alpha": 0.5})", kAt + "/alpha", "unknown key");
  ExpectError(R"({"type": "polyline", "points": [[0,0],[1,1]], "closed": true})", kAt + "/closed", "unknown key");
  ExpectError(R"({"type": "polyline", "points": [[0,0],[1,1]], "a/b~": 1})", kAt + "/a~1b~0", "unknown key");
  ExpectError(R"({"type": "cubic", "pieces": [{"a": [0,0], "b": [0,0], "c": [1,0], "d": [0,0], "e": [1,1]}]})",
              kAt + "/pieces/0/e", "unknown key");
  ExpectError(R"({"type": "cubic", "pieces": [{"a": [0,0], "b": [0,0], "c": [1,0]}]})", kAt + "/pieces/0",
              "missing key \"d\"");
  ExpectError(R"({"type": "cubic", "points": [[0,0],[1,1]]})", kAt + "/points", "unknown key");
}

TEST(ParsePath, RejectsBadPointCounts) {
  ExpectError(R"({"type": "bezier", "points": [[0,0],[1,1],[2,1],[3,0],[4,0]]})", kAt + "/points",
              "3n+1 control points (4, 7, 10, ...), got 5");
  ExpectError(R"({"type": "bezier", "points": [[0,0],[1,1],[2,1],[3,0],[4,0],[5,0]]})", kAt + "/points", "got 6");
  ExpectError(R"({"type": "bezier", "points": [[0,0],[1,1],[2,1]]})", kAt + "/points", "too few points: bezier needs at least 4, got 3");
  ExpectError(R"({"type": "catmull-rom", "points": [[0,0]]})", kAt + "/points", "too few points: catmull-rom needs at least 2");
  ExpectError(R"({"type": "polyline", "points": []})", kAt + "/points", "too few points: polyline needs at least 2, got 0");
  ExpectError(R"({"type": "cubic", "pieces": []})", kAt + "/pieces", "too few pieces");
}

TEST(ParsePath, RejectsCoordinateCountOtherThanAxisCount) {
  ExpectError(R"({"type": "bezier", "points": [[0,0],[1,1,0],[2,1],[3,0]]})", kAt + "/points/1",
              "has 3 coordinates; the scenario has 2 axes");
  ExpectError(R"({"type": "polyline", "points": [[0,0],[1,1]]})", kAt + "/points/0", "has 2 coordinates; the scenario has 3 axes", 3);
  ExpectError(R"({"type": "polyline", "points": [[0],[1]]})", kAt + "/points/0", "has 1 coordinates; the scenario has 2 axes");
  ExpectError(R"({"type": "cubic", "pieces": [{"a": [0,0], "b": [0,0], "c": [1], "d": [0,0]}]})", kAt + "/pieces/0/c",
              "has 1 coefficients");
}

TEST(ParsePath, RejectsNonFiniteAndHugeNumbers) {
  json j = json::parse(R"({"type": "polyline", "points": [[0,0],[1,1]]})");
  j["points"][1][0] = std::numeric_limits<double>::quiet_NaN();
  auto [at, message] = ErrorOf(j);
  EXPECT_EQ(at, kAt + "/points/1/0");
  EXPECT_NE(message.find("finite"), std::string::npos);
  j["points"][1][0] = -std::numeric_limits<double>::infinity();
  std::tie(at, message) = ErrorOf(j);
  EXPECT_EQ(at, kAt + "/points/1/0");
  json k = json::parse(R"({"type": "catmull-rom", "points": [[0,0],[1,1]]})");
  k["alpha"] = std::numeric_limits<double>::infinity();
  std::tie(at, message) = ErrorOf(k);
  EXPECT_EQ(at, kAt + "/alpha");
  json c = json::parse(R"({"type": "cubic", "pieces": [{"a": [0,0], "b": [0,0], "c": [1,0], "d": [0,0]}]})");
  c["pieces"][0]["b"][1] = std::numeric_limits<double>::quiet_NaN();
  std::tie(at, message) = ErrorOf(c);
  EXPECT_EQ(at, kAt + "/pieces/0/b/1");
  ExpectError(R"({"type": "polyline", "points": [[0,0],[1,2e13]]})", kAt + "/points/1/1", "exceeds 1e12");
}

TEST(ParsePath, RejectsAlphaOutsideUnitInterval) {
  ExpectError(R"({"type": "catmull-rom", "alpha": 1.5, "points": [[0,0],[1,1]]})", kAt + "/alpha", "alpha must be in [0, 1]");
  ExpectError(R"({"type": "catmull-rom", "alpha": -0.1, "points": [[0,0],[1,1]]})", kAt + "/alpha", "alpha must be in [0, 1]");
}

TEST(ParsePath, RejectsZeroLengthPathsAndPieces) {
  ExpectError(R"({"type": "bezier", "points": [[1,1],[1,1],[1,1],[1,1]]})", kAt, "the path has zero length");
  ExpectError(R"({"type": "polyline", "points": [[0,0],[0,0]]})", kAt, "the path has zero length");
  ExpectError(R"({"type": "catmull-rom", "points": [[2,3],[2,3],[2,3]]})", kAt, "the path has zero length");
  ExpectError(R"({"type": "cubic", "pieces": [{"a": [0,0], "b": [0,0], "c": [0,0], "d": [4,0]}]})", kAt,
              "the path has zero length");
  ExpectError(R"({"type": "polyline", "points": [[0,0],[1,1],[1,1],[2,0]]})", kAt + "/points/2",
              "coincides with point 1: piece 1 would have zero length");
  ExpectError(R"({"type": "catmull-rom", "points": [[0,0],[1,1],[1,1]]})", kAt + "/points/2", "coincides with point 1");
  ExpectError(R"({"type": "bezier", "points": [[0,0],[1,1],[2,1],[3,0],[3,0],[3,0],[3,0]]})", kAt + "/points/6",
              "piece 1 would have zero length");
  ExpectError(R"({"type": "cubic", "pieces": [{"a": [0,0], "b": [0,0], "c": [1,0], "d": [0,0]},
                                              {"a": [0,0], "b": [0,0], "c": [0,0], "d": [1,0]}]})",
              kAt + "/pieces/1", "piece 1 has zero length");
  // Relative to the path's size: a 1e-13 step on a path 1000 units across is no length.
  ExpectError(R"({"type": "polyline", "points": [[1000,0],[1000,1e-13],[0,0]]})", kAt + "/points/1", "zero length");
}

TEST(ParsePath, RejectsCubicPiecesThatDoNotMeet) {
  ExpectError(R"({"type": "cubic", "pieces": [{"a": [0,0], "b": [0,0], "c": [1,0], "d": [0,0]},
                                              {"a": [0,0], "b": [0,0], "c": [1,0], "d": [1,0.001]}]})",
              kAt + "/pieces/1/d", "piece 1 starts at (1, 0.001) but piece 0 ends at (1, 0)");
}

TEST(ParsePath, CallerBugsAreNotInputErrors) {
  EXPECT_THROW(ParsePath(json::parse(R"({"type": "polyline", "points": [[0],[1]]})"), kFile, kAt, 0),
               std::invalid_argument);
  EXPECT_THROW(ParsePath(json::parse(R"({"type": "polyline", "points": [[0],[1]]})"), kFile, kAt, 9),
               std::invalid_argument);
}

}  // namespace
}  // namespace glidepath::host
