// ParseProfile: every profile type read back, and every bad parameter refused at its pointer.
#include "glidepath/host/profiles/parse_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "glidepath/common/input_error.h"

namespace glidepath::host {
namespace {

using nlohmann::json;

constexpr const char* kFile = "scenario.json";
constexpr const char* kAt = "/moves/2/profile";

ProfileSpec Parse(const json& j) { return ParseProfile(j, kFile, kAt); }

// The pointer and message of the InputError that parsing `j` throws ("" when none is thrown).
std::string ErrorPointer(const json& j, std::string* message = nullptr) {
  try {
    Parse(j);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    if (message) *message = e.message();
    return e.pointer();
  }
  return "";
}

TEST(ParseProfile, ReadsEveryType) {
  ProfileSpec ease = Parse(json::parse(R"({"type":"ease","k1":0.2,"k2":0.8,"duration_s":8})"));
  EXPECT_EQ(ease.type, ProfileType::kEase);
  EXPECT_DOUBLE_EQ(ease.k1, 0.2);
  EXPECT_DOUBLE_EQ(ease.k2, 0.8);
  EXPECT_DOUBLE_EQ(ease.duration_s, 8);
  EXPECT_FALSE(ease.fit);

  ProfileSpec accel =
      Parse(json::parse(R"({"type":"accel","t1":0,"t2":1,"duration_s":2.5,"fit":true})"));
  EXPECT_EQ(accel.type, ProfileType::kAccel);
  EXPECT_EQ(accel.t1, 0);
  EXPECT_EQ(accel.t2, 1);
  EXPECT_TRUE(accel.fit);

  ProfileSpec constant = Parse(json::parse(R"({"type":"constant","duration_s":3})"));
  EXPECT_EQ(constant.type, ProfileType::kConstant);
  EXPECT_EQ(constant.duration_s, 3);

  ProfileSpec table = Parse(json::parse(
      R"({"type":"table","points":[[0,0],[0.5,0.2],[0.75,0.2],[1,1]],"duration_s":4})"));
  EXPECT_EQ(table.type, ProfileType::kTable);
  ASSERT_EQ(table.points.size(), 4u);
  EXPECT_EQ(table.points[1].tau, 0.5);
  EXPECT_EQ(table.points[1].s, 0.2);

  ProfileSpec trapezoid = Parse(json::parse(R"({"type":"trapezoid","v_max":250,"a_max":1500})"));
  EXPECT_EQ(trapezoid.type, ProfileType::kTrapezoid);
  EXPECT_EQ(trapezoid.v_max, 250);
  EXPECT_EQ(trapezoid.a_max, 1500);
  EXPECT_EQ(trapezoid.duration_s, 0);

  ProfileSpec scurve =
      Parse(json::parse(R"({"type":"scurve","v_max":1,"a_max":2,"j_max":3,"fit":false})"));
  EXPECT_EQ(scurve.type, ProfileType::kScurve);
  EXPECT_EQ(scurve.j_max, 3);
}

struct BadCase {
  const char* json_text;
  const char* pointer;  // relative to kAt
  const char* message_part;
};

TEST(ParseProfile, RefusesEveryBadParameterAtItsPointer) {
  const BadCase cases[] = {
      {R"([1, 2])", "", "object"},
      {R"({"duration_s": 3})", "", "type"},
      {R"({"type": 3, "duration_s": 3})", "/type", "string"},
      {R"({"type": "linear", "duration_s": 3})", "/type", "unknown profile type"},
      {R"({"type": "constant"})", "", "duration_s"},
      {R"({"type": "constant", "duration_s": 3, "speed": 1})", "/speed", "unknown key"},
      {R"({"type": "constant", "duration_s": 3, "a/b~c": 1})", "/a~1b~0c", "unknown key"},
      {R"({"type": "constant", "duration_s": "3"})", "/duration_s", "number"},
      {R"({"type": "constant", "duration_s": true})", "/duration_s", "number"},
      {R"({"type": "constant", "duration_s": 0})", "/duration_s", "greater than 0"},
      {R"({"type": "constant", "duration_s": -1})", "/duration_s", "greater than 0"},
      {R"({"type": "constant", "duration_s": 3, "fit": 1})", "/fit", "true or false"},
      {R"({"type": "ease", "k1": 0.9, "k2": 0.8, "duration_s": 8})", "/k1", "must not exceed k2"},
      {R"({"type": "ease", "k1": -0.1, "k2": 0.8, "duration_s": 8})", "/k1", "[0, 1]"},
      {R"({"type": "ease", "k1": 0.1, "k2": 1.2, "duration_s": 8})", "/k2", "[0, 1]"},
      {R"({"type": "ease", "k1": 0.1, "duration_s": 8})", "", "\"k2\""},
      {R"({"type": "ease", "k1": null, "k2": 0.5, "duration_s": 8})", "/k1", "number"},
      {R"({"type": "ease", "k1": 0.1, "k2": 0.5, "t1": 0.2, "duration_s": 8})", "/t1",
       "unknown key"},
      {R"({"type": "accel", "t1": 1.5, "t2": 0.8, "duration_s": 8})", "/t1", "[0, 1]"},
      {R"({"type": "accel", "t1": -0.5, "t2": 0.8, "duration_s": 8})", "/t1", "[0, 1]"},
      {R"({"type": "accel", "t1": 0.5, "t2": 1.01, "duration_s": 8})", "/t2", "[0, 1]"},
      {R"({"type": "accel", "t1": 0.6, "t2": 0.5, "duration_s": 8})", "/t1", "must not exceed t2"},
      {R"({"type": "trapezoid", "v_max": 0, "a_max": 1})", "/v_max", "greater than 0"},
      {R"({"type": "trapezoid", "v_max": -2, "a_max": 1})", "/v_max", "greater than 0"},
      {R"({"type": "trapezoid", "v_max": 2, "a_max": 0})", "/a_max", "greater than 0"},
      {R"({"type": "trapezoid", "v_max": 2, "a_max": 1, "duration_s": 3})", "/duration_s",
       "not allowed"},
      {R"({"type": "trapezoid", "v_max": 2})", "", "\"a_max\""},
      {R"({"type": "scurve", "v_max": 2, "a_max": 1, "j_max": -1})", "/j_max", "greater than 0"},
      {R"({"type": "scurve", "v_max": 2, "a_max": 1})", "", "\"j_max\""},
      {R"({"type": "scurve", "v_max": 2, "a_max": 1, "j_max": 5, "duration_s": 1})", "/duration_s",
       "not allowed"},
      {R"({"type": "table", "points": [[0, 0], [1, 1]]})", "", "duration_s"},
      {R"({"type": "table", "points": {"a": 1}, "duration_s": 1})", "/points", "array"},
      {R"({"type": "table", "points": [[0, 0]], "duration_s": 1})", "/points", "at least 2"},
      {R"({"type": "table", "points": [[0, 0], [0.5], [1, 1]], "duration_s": 1})", "/points/1",
       "pair"},
      {R"({"type": "table", "points": [[0, 0], [0.5, "x"], [1, 1]], "duration_s": 1})",
       "/points/1/1", "number"},
      {R"({"type": "table", "points": [[0, 0.1], [1, 1]], "duration_s": 1})", "/points/0",
       "[0, 0]"},
      {R"({"type": "table", "points": [[0, 0], [1, 0.9]], "duration_s": 1})", "/points/1",
       "[1, 1]"},
      {R"({"type": "table", "points": [[0, 0], [0.5, 0.6], [0.7, 0.5], [0.8, 0.4], [1, 1]],
           "duration_s": 1})",
       "/points/2", "s decreases"},
      {R"({"type": "table", "points": [[0, 0], [0.5, 0.2], [0.5, 0.3], [1, 1]], "duration_s": 1})",
       "/points/2", "tau must increase"},
      {R"({"type": "table", "points": [[0, 0], [0.6, 0.2], [0.4, 0.3], [1, 1]], "duration_s": 1})",
       "/points/2", "tau must increase"},
      {R"({"type": "table", "points": [[0, 0], [0.5, 0.2], [0.50000001, 0.3], [1, 1]],
           "duration_s": 1})",
       "/points/2", "2^-24"},
      {R"({"type": "table", "points": [[0, 0], [0.5, 1.2], [1, 1]], "duration_s": 1})", "/points/1",
       "[0, 1]"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.json_text);
    std::string message;
    EXPECT_EQ(ErrorPointer(json::parse(c.json_text), &message), std::string(kAt) + c.pointer);
    EXPECT_NE(message.find(c.message_part), std::string::npos) << message;
  }
}

TEST(ParseProfile, RefusesNonFiniteNumbers) {
  const double values[] = {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  for (double v : values) {
    json ease = {{"type", "ease"}, {"k1", 0.1}, {"k2", v}, {"duration_s", 2}};
    EXPECT_EQ(ErrorPointer(ease), std::string(kAt) + "/k2");
    json scurve = {{"type", "scurve"}, {"v_max", 1}, {"a_max", v}, {"j_max", 3}};
    EXPECT_EQ(ErrorPointer(scurve), std::string(kAt) + "/a_max");
    json constant = {{"type", "constant"}, {"duration_s", v}};
    EXPECT_EQ(ErrorPointer(constant), std::string(kAt) + "/duration_s");
    json table = {{"type", "table"}, {"points", {{0, 0}, {0.5, v}, {1, 1}}}, {"duration_s", 1}};
    EXPECT_EQ(ErrorPointer(table), std::string(kAt) + "/points/1/1");
  }
}

TEST(ParseProfile, RefusesTablesLargerThanTheCore) {
  json points = json::array();
  for (size_t i = 0; i <= kMaxTablePoints; ++i) {
    const double x = static_cast<double>(i) / static_cast<double>(kMaxTablePoints);
    points.push_back({x, x});
  }
  json table = {{"type", "table"}, {"points", points}, {"duration_s", 1}};
  std::string message;
  EXPECT_EQ(ErrorPointer(table, &message), std::string(kAt) + "/points");
  EXPECT_NE(message.find("at most 65"), std::string::npos) << message;
  points.erase(points.begin() + 1);  // exactly kMaxTablePoints: accepted
  table["points"] = points;
  EXPECT_EQ(Parse(table).points.size(), kMaxTablePoints);
}

}  // namespace
}  // namespace glidepath::host
