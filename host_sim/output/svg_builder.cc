// SvgBuilder: elements as text, and tick values with their labels.
#include "glidepath/host/output/svg_builder.h"

#include <cmath>
#include <cstdio>

#include "glidepath/common/input_file.h"

namespace glidepath::host {

std::string SvgEscape(const std::string& text) {
  std::string out;
  // XML 1.0 allows no control characters but tab and newlines: write them as visible escapes.
  for (const char c : EscapeControlCharacters(text)) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string SvgCoord(double value) {
  char text[32];
  const double rounded = std::round(value * 10.0) / 10.0;
  std::snprintf(text, sizeof text, "%.1f", rounded == 0.0 ? 0.0 : rounded);
  return text;
}

Ticks NiceTicks(double lo, double hi, int target) {
  Ticks ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double normalized = raw / magnitude;
  const double step = (normalized < 1.5 ? 1.0 : normalized < 3.0 ? 2.0 : normalized < 7.0 ? 5.0 : 10.0) * magnitude;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
    const double value = k * step;
    char label[32];
    std::snprintf(label, sizeof label, "%.*f", decimals, value == 0.0 ? 0.0 : value);
    ticks.values.push_back(value);
    ticks.labels.push_back(label);
  }
  return ticks;
}

SvgBuilder::SvgBuilder(double width, double height) : width_(width), height_(height) {}

void SvgBuilder::Rect(double x, double y, double w, double h, const std::string& style) {
  body_ += "<rect x=\"" + SvgCoord(x) + "\" y=\"" + SvgCoord(y) + "\" width=\"" + SvgCoord(w) +
           "\" height=\"" + SvgCoord(h) + "\" " + style + "/>\n";
}

void SvgBuilder::Line(double x1, double y1, double x2, double y2, const std::string& style) {
  body_ += "<line x1=\"" + SvgCoord(x1) + "\" y1=\"" + SvgCoord(y1) + "\" x2=\"" + SvgCoord(x2) +
           "\" y2=\"" + SvgCoord(y2) + "\" " + style + "/>\n";
}

void SvgBuilder::Polyline(const std::string& points, const std::string& style) {
  if (points.empty()) return;
  body_ += "<polyline fill=\"none\" points=\"" + points + "\" " + style + "/>\n";
}

void SvgBuilder::Circle(double cx, double cy, double r, const std::string& style) {
  body_ += "<circle cx=\"" + SvgCoord(cx) + "\" cy=\"" + SvgCoord(cy) + "\" r=\"" + SvgCoord(r) +
           "\" " + style + "/>\n";
}

void SvgBuilder::Text(double x, double y, const std::string& text, const std::string& style,
                      const std::string& anchor, double rotate) {
  body_ += "<text x=\"" + SvgCoord(x) + "\" y=\"" + SvgCoord(y) + "\" text-anchor=\"" + anchor + "\"";
  if (rotate != 0.0) {
    body_ += " transform=\"rotate(" + SvgCoord(rotate) + " " + SvgCoord(x) + " " + SvgCoord(y) + ")\"";
  }
  body_ += " " + style + ">" + SvgEscape(text) + "</text>\n";
}

void SvgBuilder::BeginClip(const std::string& id, double x, double y, double w, double h) {
  body_ += "<clipPath id=\"" + id + "\"><rect x=\"" + SvgCoord(x) + "\" y=\"" + SvgCoord(y) +
           "\" width=\"" + SvgCoord(w) + "\" height=\"" + SvgCoord(h) + "\"/></clipPath>\n";
  body_ += "<g clip-path=\"url(#" + id + ")\">\n";
}

void SvgBuilder::EndClip() { body_ += "</g>\n"; }

std::string SvgBuilder::Finish() const {
  const std::string w = SvgCoord(width_);
  const std::string h = SvgCoord(height_);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + w + "\" height=\"" + h +
         "\" viewBox=\"0 0 " + w + " " + h + "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
         "<rect x=\"0\" y=\"0\" width=\"" + w + "\" height=\"" + h + "\" fill=\"#ffffff\"/>\n" +
         body_ + "</svg>\n";
}

}  // namespace glidepath::host
