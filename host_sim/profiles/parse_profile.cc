// ParseProfile: the scenario's profile object, checked key by key, errors at the offending value.
#include "glidepath/host/profiles/parse_profile.h"

#include <cmath>
#include <initializer_list>

#include "glidepath/host/profiles/table_check.h"
#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"

namespace glidepath::host {

namespace {

// The pointer of a key, relative to the profile object.
std::string Key(const std::string& key) { return JsonPointerAppend("", key); }

// Reads one profile object; every error names the file and the offending value's pointer.
class Reader {
 public:
  Reader(const nlohmann::json& j, const std::string& file, const std::string& pointer)
      : j_(j), file_(file), pointer_(pointer) {}

  // `at` is the offending value's pointer relative to the profile object ("" for the object).
  [[noreturn]] void Fail(const std::string& at, const std::string& message) const {
    throw InputError(file_, pointer_ + at, message);
  }

  // Rejects every key outside `allowed`, and requires each of `required`.
  void CheckKeys(const std::string& type_name, std::initializer_list<const char*> allowed,
                 std::initializer_list<const char*> required) const {
    for (const auto& item : j_.items()) {
      bool known = false;
      for (const char* name : allowed) known = known || item.key() == name;
      if (known) continue;
      std::string list;
      for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
      if (item.key() == "duration_s") {
        Fail(Key(item.key()),
             "a " + type_name +
                 " profile computes its duration from its limits; duration_s is not allowed");
      }
      Fail(Key(item.key()), "unknown key \"" + item.key() + "\" in a " + type_name +
                                " profile (allowed: " + list + ")");
    }
    for (const char* name : required) {
      if (!j_.contains(name)) Fail("", "a " + type_name + " profile needs \"" + name + "\"");
    }
  }

  double Finite(const nlohmann::json& value, const std::string& at) const {
    if (!value.is_number()) Fail(at, "must be a number");
    const double v = value.get<double>();
    if (!std::isfinite(v)) Fail(at, "must be a finite number");
    return v;
  }

  double Num(const char* key) const { return Finite(j_.at(key), Key(key)); }

  double Positive(const char* key) const {
    const double v = Num(key);
    if (!(v > 0)) Fail(Key(key), std::string(key) + " must be greater than 0, not " + MessageNumber(v));
    return v;
  }

  double Fraction(const char* key) const {
    const double v = Num(key);
    if (v < 0 || v > 1) Fail(Key(key), std::string(key) + " must lie in [0, 1], not " + MessageNumber(v));
    return v;
  }

  bool Fit() const {
    if (!j_.contains("fit")) return false;
    const nlohmann::json& value = j_.at("fit");
    if (!value.is_boolean()) Fail("/fit", "must be true or false");
    return value.get<bool>();
  }

  std::vector<TablePoint> Points() const {
    const nlohmann::json& value = j_.at("points");
    if (!value.is_array()) Fail("/points", "must be an array of [tau, s] pairs");
    std::vector<TablePoint> points;
    for (size_t i = 0; i < value.size(); ++i) {
      const std::string key = "/points/" + std::to_string(i);
      const nlohmann::json& p = value[i];
      if (!p.is_array() || p.size() != 2) Fail(key, "a table point must be a pair [tau, s]");
      points.push_back({Finite(p[0], key + "/0"), Finite(p[1], key + "/1")});
    }
    if (const auto problem = FindTableProblem(points)) {
      Fail(problem->point ? "/points/" + std::to_string(*problem->point) : "/points",
           problem->message);
    }
    return points;
  }

 private:
  const nlohmann::json& j_;
  const std::string& file_;
  const std::string& pointer_;
};

}  // namespace

ProfileSpec ParseProfile(const nlohmann::json& j, const std::string& file,
                         const std::string& pointer) {
  const Reader r(j, file, pointer);
  if (!j.is_object()) r.Fail("", "a profile must be an object with a \"type\"");
  if (!j.contains("type")) r.Fail("", "a profile needs a \"type\"");
  const nlohmann::json& type_value = j.at("type");
  if (!type_value.is_string()) r.Fail("/type", "must be a string");
  const std::string type = type_value.get<std::string>();

  ProfileSpec spec;
  if (type == "constant") {
    r.CheckKeys(type, {"type", "duration_s", "fit"}, {"duration_s"});
    spec.type = ProfileType::kConstant;
  } else if (type == "ease") {
    r.CheckKeys(type, {"type", "k1", "k2", "duration_s", "fit"}, {"k1", "k2", "duration_s"});
    spec.type = ProfileType::kEase;
    spec.k1 = r.Fraction("k1");
    spec.k2 = r.Fraction("k2");
    if (spec.k1 > spec.k2) {
      r.Fail("/k1", "k1 (" + MessageNumber(spec.k1) + ") must not exceed k2 (" + MessageNumber(spec.k2) + ")");
    }
  } else if (type == "accel") {
    r.CheckKeys(type, {"type", "t1", "t2", "duration_s", "fit"}, {"t1", "t2", "duration_s"});
    spec.type = ProfileType::kAccel;
    spec.t1 = r.Fraction("t1");
    spec.t2 = r.Fraction("t2");
    if (spec.t1 > spec.t2) {
      r.Fail("/t1", "t1 (" + MessageNumber(spec.t1) + ") must not exceed t2 (" + MessageNumber(spec.t2) + ")");
    }
  } else if (type == "table") {
    r.CheckKeys(type, {"type", "points", "duration_s", "fit"}, {"points", "duration_s"});
    spec.type = ProfileType::kTable;
    spec.points = r.Points();
  } else if (type == "trapezoid") {
    r.CheckKeys(type, {"type", "v_max", "a_max", "fit"}, {"v_max", "a_max"});
    spec.type = ProfileType::kTrapezoid;
    spec.v_max = r.Positive("v_max");
    spec.a_max = r.Positive("a_max");
  } else if (type == "scurve") {
    r.CheckKeys(type, {"type", "v_max", "a_max", "j_max", "fit"}, {"v_max", "a_max", "j_max"});
    spec.type = ProfileType::kScurve;
    spec.v_max = r.Positive("v_max");
    spec.a_max = r.Positive("a_max");
    spec.j_max = r.Positive("j_max");
  } else if (type == "optimal") {
    r.CheckKeys(type, {"type", "v_path"}, {});
    spec.type = ProfileType::kTable;
    spec.optimal = true;
    if (j.contains("v_path")) spec.v_path = r.Positive("v_path");
  } else {
    r.Fail("/type", "unknown profile type \"" + type +
                        "\" (known: constant, ease, accel, table, trapezoid, scurve, optimal)");
  }
  if (j.contains("duration_s")) spec.duration_s = r.Positive("duration_s");
  spec.fit = r.Fit();
  return spec;
}

}  // namespace glidepath::host
