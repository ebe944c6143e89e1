// SvgBuilder: the few SVG elements the plots use, written as text, plus axis tick choice.
#pragma once

#include <string>
#include <vector>

namespace glidepath::host {

// Escapes &, <, >, " for text and attribute values, and control characters as visible
// escapes (EscapeControlCharacters), so that any outside text keeps plot.svg well-formed XML.
std::string SvgEscape(const std::string& text);

// A number with one decimal, without "-0.0" (coordinates).
std::string SvgCoord(double value);

// Round tick values (1, 2 or 5 times a power of ten) covering [lo, hi], about `target` of them,
// and the labels for them with just enough decimals.
struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};
Ticks NiceTicks(double lo, double hi, int target);

class SvgBuilder {
 public:
  SvgBuilder(double width, double height);

  void Rect(double x, double y, double w, double h, const std::string& style);
  void Line(double x1, double y1, double x2, double y2, const std::string& style);
  // Points as "x,y x,y ..." built by the caller with SvgCoord.
  void Polyline(const std::string& points, const std::string& style);
  void Circle(double cx, double cy, double r, const std::string& style);
  // anchor: "start", "middle" or "end"; `rotate` in degrees about (x, y).
  void Text(double x, double y, const std::string& text, const std::string& style,
            const std::string& anchor = "start", double rotate = 0.0);
  void BeginClip(const std::string& id, double x, double y, double w, double h);
  void EndClip();
  void Raw(const std::string& text) { body_ += text; }

  std::string Finish() const;

 private:
  double width_;
  double height_;
  std::string body_;
};

}  // namespace glidepath::host
