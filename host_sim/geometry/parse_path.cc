// ParsePath: reads and checks a path object; every error names the offending value's JSON pointer.
#include "glidepath/host/geometry/parse_path.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "glidepath/host/geometry/builders.h"
#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"

namespace glidepath::host {

using nlohmann::json;

namespace {

constexpr double kMaxMagnitude = 1e12;
// A piece whose control polygon is shorter than this fraction of the path's largest coordinate
// is treated as having zero length: its parameter would carry no usable arc length.
constexpr double kZeroLengthFraction = 1e-12;
// Cubic pieces meet when the gap at the join is within this fraction of max(1, coordinate).
constexpr double kJoinFraction = 1e-9;

std::string Index(std::size_t i) { return std::to_string(i); }

std::string Coordinates(const Point& p, int axes) {
  std::string out = "(";
  for (int i = 0; i < axes; ++i) out += (i ? ", " : "") + MessageNumber(p[i]);
  return out + ")";
}

const char* KindOf(const json& v) {
  switch (v.type()) {
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::null: return "null";
    case json::value_t::discarded: return "a discarded value";
    default: return "a number";
  }
}

// The reader of one path object: knows the file, so that each check names only its pointer.
class PathReader {
 public:
  PathReader(const std::string& file, int axes) : file_(file), axes_(axes) {}

  [[noreturn]] void Fail(const std::string& pointer, const std::string& message) const {
    throw InputError(file_, pointer, message);
  }

  void RequireObject(const json& v, const std::string& pointer) const {
    if (!v.is_object()) Fail(pointer, std::string("must be an object, not ") + KindOf(v));
  }

  // Rejects keys outside `allowed`; `what` names the object for the message.
  void CheckKeys(const json& object, const std::string& pointer, std::initializer_list<const char*> allowed,
                 const std::string& what) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool known = false;
      for (const char* key : allowed) known = known || it.key() == key;
      if (known) continue;
      std::string list;
      std::size_t k = 0;
      for (const char* key : allowed) {
        list += (k == 0 ? "" : (k + 1 == allowed.size() ? " and " : ", "));
        list += std::string("\"") + key + "\"";
        ++k;
      }
      Fail(JsonPointerAppend(pointer, it.key()), "unknown key (" + what + " has " + list + ")");
    }
  }

  const json& Member(const json& object, const std::string& pointer, const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) Fail(pointer, std::string("missing key \"") + key + "\"");
    return *it;
  }

  double ReadNumber(const json& v, const std::string& pointer) const {
    if (!v.is_number()) Fail(pointer, std::string("must be a number, not ") + KindOf(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(pointer, "must be a finite number");
    if (std::fabs(x) > kMaxMagnitude) Fail(pointer, "magnitude " + MessageNumber(x) + " exceeds 1e12");
    return x;
  }

  // An array of one number per axis.
  Point ReadVector(const json& v, const std::string& pointer, const char* what) const {
    if (!v.is_array()) Fail(pointer, std::string("must be an array of numbers, not ") + KindOf(v));
    if (v.size() != static_cast<std::size_t>(axes_)) {
      Fail(pointer, std::string("has ") + Index(v.size()) + " " + what + "; the scenario has " + Index(axes_) +
                        (axes_ == 1 ? " axis" : " axes"));
    }
    Point p{};
    for (std::size_t i = 0; i < v.size(); ++i) p[i] = ReadNumber(v[i], JsonPointerAppend(pointer, Index(i)));
    return p;
  }

  // The "points" array, after its count is checked against `minimum` (and 3n+1 for Bezier).
  std::vector<Point> ReadPoints(const json& object, const std::string& pointer, const std::string& type,
                                std::size_t minimum, bool bezier) const {
    const json& points = Member(object, pointer, "points");
    const std::string at = JsonPointerAppend(pointer, "points");
    if (!points.is_array()) Fail(at, std::string("must be an array of points, not ") + KindOf(points));
    if (points.size() < minimum) {
      Fail(at, "too few points: " + type + " needs at least " + Index(minimum) + ", got " + Index(points.size()));
    }
    if (bezier && (points.size() - 1) % 3 != 0) {
      Fail(at, "bezier needs 3n+1 control points (4, 7, 10, ...), got " + Index(points.size()));
    }
    std::vector<Point> out;
    for (std::size_t k = 0; k < points.size(); ++k) {
      out.push_back(ReadVector(points[k], JsonPointerAppend(at, Index(k)), "coordinates"));
    }
    return out;
  }

  int axes() const { return axes_; }

 private:
  const std::string& file_;
  int axes_;
};

double LargestCoordinate(const std::vector<Point>& points, int axes) {
  double scale = 0.0;
  for (const Point& p : points) {
    for (int i = 0; i < axes; ++i) scale = std::max(scale, std::fabs(p[i]));
  }
  return scale;
}

double PolygonLength(const std::vector<Point>& points, std::size_t first, std::size_t last, int axes) {
  double length = 0.0;
  for (std::size_t k = first; k < last; ++k) length += Distance(points[k], points[k + 1], axes);
  return length;
}

// Checks that the pieces, each the control polygon points[k*step .. k*step+step], have length.
// The error for a zero-length piece points at the piece's last point.
void CheckLengths(const PathReader& reader, const std::vector<Point>& points, std::size_t step,
                  const std::string& pointer, const std::string& points_pointer) {
  const int axes = reader.axes();
  const double threshold = kZeroLengthFraction * LargestCoordinate(points, axes);
  if (PolygonLength(points, 0, points.size() - 1, axes) <= threshold) {
    reader.Fail(pointer, "the path has zero length (all its points coincide)");
  }
  for (std::size_t k = 0; k + step < points.size(); k += step) {
    if (PolygonLength(points, k, k + step, axes) > threshold) continue;
    const std::size_t piece = k / step;
    const std::string what = step == 1 ? "coincides with point " + Index(k)
                                       : "ends a piece whose control points " + Index(k) + ".." + Index(k + step) +
                                             " coincide";
    reader.Fail(JsonPointerAppend(points_pointer, Index(k + step)),
                what + ": piece " + Index(piece) + " would have zero length");
  }
}

Path ReadCubic(const PathReader& reader, const json& j, const std::string& pointer) {
  const json& pieces = reader.Member(j, pointer, "pieces");
  const std::string at = JsonPointerAppend(pointer, "pieces");
  if (!pieces.is_array()) reader.Fail(at, std::string("must be an array of pieces, not ") + KindOf(pieces));
  if (pieces.empty()) reader.Fail(at, "too few pieces: cubic needs at least 1, got 0");
  const int axes = reader.axes();
  std::vector<CubicPiece> out;
  std::vector<Point> polygon;  // every piece's four control points, for the length checks
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const std::string piece_at = JsonPointerAppend(at, Index(k));
    reader.RequireObject(pieces[k], piece_at);
    reader.CheckKeys(pieces[k], piece_at, {"a", "b", "c", "d"}, "a cubic piece");
    CubicPiece piece;
    piece.a = reader.ReadVector(reader.Member(pieces[k], piece_at, "a"), JsonPointerAppend(piece_at, "a"), "coefficients");
    piece.b = reader.ReadVector(reader.Member(pieces[k], piece_at, "b"), JsonPointerAppend(piece_at, "b"), "coefficients");
    piece.c = reader.ReadVector(reader.Member(pieces[k], piece_at, "c"), JsonPointerAppend(piece_at, "c"), "coefficients");
    piece.d = reader.ReadVector(reader.Member(pieces[k], piece_at, "d"), JsonPointerAppend(piece_at, "d"), "coefficients");
    const std::vector<Point> control = ControlPoints(piece, axes);
    polygon.insert(polygon.end(), control.begin(), control.end());
    out.push_back(piece);
  }
  const double threshold = kZeroLengthFraction * LargestCoordinate(polygon, axes);
  double total = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) total += PolygonLength(polygon, 4 * k, 4 * k + 3, axes);
  if (total <= threshold) reader.Fail(pointer, "the path has zero length (every piece is a constant)");
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (PolygonLength(polygon, 4 * k, 4 * k + 3, axes) <= threshold) {
      reader.Fail(JsonPointerAppend(at, Index(k)), "piece " + Index(k) + " has zero length (a, b and c are zero)");
    }
    if (k == 0) continue;
    const Point end = polygon[4 * k - 1];
    double scale = 1.0;
    for (int i = 0; i < axes; ++i) scale = std::max({scale, std::fabs(end[i]), std::fabs(out[k].d[i])});
    if (JoinGap(out[k - 1], out[k], axes) > kJoinFraction * scale) {
      reader.Fail(JsonPointerAppend(JsonPointerAppend(at, Index(k)), "d"),
                  "piece " + Index(k) + " starts at " + Coordinates(out[k].d, axes) + " but piece " + Index(k - 1) +
                      " ends at " + Coordinates(end, axes) + " (a + b + c + d)");
    }
  }
  return Path(axes, std::move(out));
}

}  // namespace

Path ParsePath(const json& j, const std::string& file, const std::string& pointer, int axis_count) {
  if (axis_count < 1 || axis_count > kMaxAxes) {
    throw std::invalid_argument("ParsePath: axis count " + std::to_string(axis_count) + " is not in 1..8");
  }
  const PathReader reader(file, axis_count);
  reader.RequireObject(j, pointer);
  const json& type_value = reader.Member(j, pointer, "type");
  const std::string type_at = JsonPointerAppend(pointer, "type");
  if (!type_value.is_string()) reader.Fail(type_at, std::string("must be a string, not ") + KindOf(type_value));
  const std::string type = type_value.get<std::string>();
  const std::string points_at = JsonPointerAppend(pointer, "points");
  try {
    if (type == "cubic") {
      reader.CheckKeys(j, pointer, {"type", "pieces"}, "a cubic path");
      return ReadCubic(reader, j, pointer);
    }
    if (type == "bezier") {
      reader.CheckKeys(j, pointer, {"type", "points"}, "a bezier path");
      const std::vector<Point> points = reader.ReadPoints(j, pointer, type, 4, true);
      CheckLengths(reader, points, 3, pointer, points_at);
      return MakeBezierPath(axis_count, points);
    }
    if (type == "polyline") {
      reader.CheckKeys(j, pointer, {"type", "points"}, "a polyline path");
      const std::vector<Point> points = reader.ReadPoints(j, pointer, type, 2, false);
      CheckLengths(reader, points, 1, pointer, points_at);
      return MakePolylinePath(axis_count, points);
    }
    if (type == "catmull-rom") {
      reader.CheckKeys(j, pointer, {"type", "points", "alpha"}, "a catmull-rom path");
      double alpha = kCentripetalAlpha;
      if (const auto it = j.find("alpha"); it != j.end()) {
        const std::string alpha_at = JsonPointerAppend(pointer, "alpha");
        alpha = reader.ReadNumber(*it, alpha_at);
        if (alpha < 0.0 || alpha > 1.0) reader.Fail(alpha_at, "alpha must be in [0, 1], got " + MessageNumber(alpha));
      }
      const std::vector<Point> points = reader.ReadPoints(j, pointer, type, 2, false);
      CheckLengths(reader, points, 1, pointer, points_at);
      return MakeCatmullRomPath(axis_count, points, alpha);
    }
  } catch (const std::invalid_argument& e) {
    // The checks above are meant to leave nothing for the builders to reject; if one still
    // does, the user gets its reason at the path rather than an internal error.
    reader.Fail(pointer, e.what());
  }
  reader.Fail(type_at, "unknown path type \"" + type + "\" (expected \"bezier\", \"catmull-rom\", \"polyline\" or \"cubic\")");
}

}  // namespace glidepath::host
