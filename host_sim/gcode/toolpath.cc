// GcodeReader: RS274/NGC's modal state machine over ParseBlock's words, one block at a time.
#include "glidepath/host/gcode/toolpath.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "glidepath/host/gcode/arc_pieces.h"
#include "glidepath/host/geometry/builders.h"

namespace glidepath::host {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMmPerInch = 25.4;
constexpr char kAxisLetters[] = {'X', 'Y', 'Z', 'A', 'B', 'C'};

int LetterIndex(char letter) {
  for (int i = 0; i < 6; ++i) {
    if (kAxisLetters[i] == letter) return i;
  }
  return -1;
}

std::string Code(char letter, int tenths) {
  char text[16];
  if (tenths % 10 == 0) {
    std::snprintf(text, sizeof text, "%c%d", letter, tenths / 10);
  } else {
    std::snprintf(text, sizeof text, "%c%d.%d", letter, tenths / 10, std::abs(tenths % 10));
  }
  return text;
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// The extremes of one axis of a cubic piece over [0, 1].
void PieceRange(const CubicPiece& piece, int axis, double* lo, double* hi) {
  const double a = piece.a[axis], b = piece.b[axis], c = piece.c[axis], d = piece.d[axis];
  auto at = [&](double u) { return ((a * u + b) * u + c) * u + d; };
  *lo = std::min(at(0), at(1));
  *hi = std::max(at(0), at(1));
  const double qa = 3 * a, qb = 2 * b, qc = c;
  std::vector<double> roots;
  if (qa == 0) {
    if (qb != 0) roots.push_back(-qc / qb);
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      roots.push_back((-qb + std::sqrt(disc)) / (2 * qa));
      roots.push_back((-qb - std::sqrt(disc)) / (2 * qa));
    }
  }
  for (const double u : roots) {
    if (u > 0 && u < 1) {
      *lo = std::min(*lo, at(u));
      *hi = std::max(*hi, at(u));
    }
  }
}

}  // namespace

GcodeReader::GcodeReader(std::istream& in, std::string file, const GcodeMachine& machine)
    : in_(in), file_(std::move(file)), machine_(machine), position_(machine.start), program_inches_(machine.inches),
      blend_(machine.blend) {}

void GcodeReader::Fail(int column, const std::string& message) const { GcodeFail(file_, line_, column, message); }

void GcodeReader::Note(const std::string& key, const std::string& text) {
  if (noted_[key]) return;
  noted_[key] = true;
  notes_.push_back(file_ + ":" + std::to_string(line_) + ": " + text);
}

// Program units to machine units for lengths (linear axes, I J K R, G64 P).
double GcodeReader::Scale() const {
  if (program_inches_ == machine_.inches) return 1.0;
  return program_inches_ ? kMmPerInch : 1.0 / kMmPerInch;
}

bool GcodeReader::ReadLine(std::string& text) {
  text.clear();
  int c = in_.get();
  if (c == std::char_traits<char>::eof()) return false;
  for (; c != std::char_traits<char>::eof() && c != '\n'; c = in_.get()) {
    // Kept bounded: ParseBlock refuses anything longer than kMaxBlockLength.
    if (text.size() <= kMaxBlockLength) text += static_cast<char>(c);
  }
  return true;
}

std::optional<ToolpathMove> GcodeReader::Next() {
  std::string text;
  while (pending_.empty() && !ended_) {
    if (!ReadLine(text)) {
      ended_ = true;
      break;
    }
    ++line_;
    ReadBlock(ParseBlock(text, file_, line_));
  }
  if (pending_.empty()) return std::nullopt;
  ToolpathMove move = std::move(pending_.front());
  pending_.pop_front();
  return move;
}

void GcodeReader::Emit(ToolpathKind kind, std::vector<CubicPiece> pieces, double feed_units_s, int column) {
  for (const CubicPiece& piece : pieces) {
    for (int a = 0; a < machine_.axis_count; ++a) {
      double lo = 0, hi = 0;
      PieceRange(piece, a, &lo, &hi);
      const char letter = [&] {
        for (int i = 0; i < 6; ++i) {
          if (machine_.axis_of_letter[i] == a) return kAxisLetters[i];
        }
        return '?';
      }();
      if (a < static_cast<int>(machine_.min.size()) && machine_.min[a] && lo < *machine_.min[a] - 1e-9) {
        Fail(column, std::string("the path leaves axis ") + letter + "'s range: it reaches " + Number(lo) +
                         ", below min " + Number(*machine_.min[a]));
      }
      if (a < static_cast<int>(machine_.max.size()) && machine_.max[a] && hi > *machine_.max[a] + 1e-9) {
        Fail(column, std::string("the path leaves axis ") + letter + "'s range: it reaches " + Number(hi) +
                         ", beyond max " + Number(*machine_.max[a]));
      }
    }
  }
  ToolpathMove move;
  move.kind = kind;
  move.pieces = std::move(pieces);
  move.feed = feed_units_s;
  move.blend = blend_;
  move.line = line_;
  move.column = column;
  pending_.push_back(std::move(move));
}

void GcodeReader::ReadBlock(const Block& block) {
  if (block.percent) return Note("%", "\"%\" lines (program markers) ignored");
  if (block.paren_comment) Note("()", "comments in ( ) ignored");
  if (block.semicolon_comment) Note(";", "comments after ; ignored");
  if (block.block_number) Note("N", "block numbers N ignored");
  if (block.checksum) Note("*", "checksums *NN checked, then ignored");
  std::map<char, Word> words;
  std::map<int, std::pair<int, int>> groups;  // modal group -> (code tenths, column)
  std::vector<std::pair<int, int>> m_codes;
  bool dwell = false;
  int dwell_column = 0;
  auto group = [&](int id, int tenths, int column) {
    const auto it = groups.find(id);
    if (it != groups.end()) {
      Fail(column, Code('G', tenths) + " and " + Code('G', it->second.first) + " are in one modal group");
    }
    groups[id] = {tenths, column};
  };
  for (const Word& w : block.words) {
    if (w.letter == 'G' || w.letter == 'M') {
      const std::optional<int> tenths = CodeTenths(w.value);
      if (!tenths) Fail(w.column, std::string(1, w.letter) + Number(w.value) + " is not a code");
      if (w.letter == 'M') {
        for (const auto& m : m_codes) {
          if (m.first == *tenths) Fail(w.column, Code('M', *tenths) + " twice in one block");
        }
        m_codes.push_back({*tenths, w.column});
        continue;
      }
      switch (*tenths) {
        case 0: case 10: case 20: case 30: case 50: case 51: group(1, *tenths, w.column); break;
        case 40: dwell = true; dwell_column = w.column; break;
        case 170: case 180: case 190: group(2, *tenths, w.column); break;
        case 200: case 210: group(6, *tenths, w.column); break;
        case 900: case 910: group(3, *tenths, w.column); break;
        case 901: case 911: group(4, *tenths, w.column); break;
        case 940: group(5, *tenths, w.column); break;
        case 610: case 611: case 640: group(13, *tenths, w.column); break;
        case 400: Note("G40", "G40 (cutter compensation off) ignored"); break;
        case 490: Note("G49", "G49 (tool length offset off) ignored"); break;
        case 540: Note("G54", "G54 (work offsets: the machine's coordinates are the program's) ignored"); break;
        case 800: Note("G80", "G80 (canned cycle off) ignored"); break;
        case 930: case 950: Fail(w.column, Code('G', *tenths) + ": only G94 (feed per minute) is supported");
        default: Fail(w.column, "unsupported G code " + Code('G', *tenths));
      }
      continue;
    }
    if (w.letter == 'S') {
      Note("S", "spindle speeds S ignored");
      continue;
    }
    if (w.letter == 'T') {
      Note("T", "tool numbers T ignored");
      continue;
    }
    const bool known = LetterIndex(w.letter) >= 0 || w.letter == 'F' || w.letter == 'I' || w.letter == 'J' ||
                       w.letter == 'K' || w.letter == 'R' || w.letter == 'P' || w.letter == 'Q';
    if (!known) Fail(w.column, std::string("unknown word ") + w.letter);
    if (words.count(w.letter)) Fail(w.column, std::string("the word ") + w.letter + " twice in one block");
    words[w.letter] = w;
  }
  std::map<char, bool> used;
  auto take = [&](char letter) -> const Word* {
    const auto it = words.find(letter);
    if (it == words.end()) return nullptr;
    used[letter] = true;
    return &it->second;
  };
  // The order of execution: feed, spindle and coolant, dwell, modes, motion, stops.
  if (const Word* f = take('F')) {
    if (f->value < 0) Fail(f->column, "a feed rate F cannot be negative");
    feed_ = f->value;
  }
  bool end = false;
  std::vector<std::pair<ToolpathKind, int>> after;
  for (const auto& [m, column] : m_codes) {
    switch (m) {
      case 0: case 10: after.push_back({ToolpathKind::kPause, column}); break;
      case 20: case 300: end = true; break;
      case 2400: after.push_back({ToolpathKind::kTrigger, column}); break;
      case 30: case 40: case 50: Note("M3", "spindle words M3 M4 M5 ignored"); break;
      case 60: Note("M6", "tool changes M6 ignored"); break;
      case 70: case 80: case 90: Note("M7", "coolant words M7 M8 M9 ignored"); break;
      default: Fail(column, "unsupported M code " + Code('M', m));
    }
  }
  if (groups.count(2)) plane_ = groups[2].first;
  if (groups.count(6)) program_inches_ = groups[6].first == 200;
  if (groups.count(3)) absolute_ = groups[3].first == 900;
  if (groups.count(4)) absolute_arcs_ = groups[4].first == 901;
  if (groups.count(13)) {
    const int mode = groups[13].first;
    if (mode == 640) {
      const Word* p = take('P');
      if (p && p->value < 0) Fail(p->column, "G64 P (the blend tolerance) cannot be negative");
      blend_ = p ? p->value * Scale() : machine_.blend;
      if (take('Q')) Note("G64Q", "G64 Q (naive cam tolerance) ignored");
    } else {
      blend_ = std::nullopt;
    }
  }
  // Targets from the axis words.
  Point target = position_;
  bool axis_words = false;
  int first_axis_column = 0;
  for (int i = 0; i < 6; ++i) {
    const Word* w = take(kAxisLetters[i]);
    if (!w) continue;
    const int axis = machine_.axis_of_letter[i];
    if (axis < 0) Fail(w->column, std::string("the machine has no ") + kAxisLetters[i] + " axis");
    const double value = i < 3 ? w->value * Scale() : w->value;
    target[axis] = absolute_ ? value : position_[axis] + value;
    if (!axis_words) first_axis_column = w->column;
    axis_words = true;
  }
  if (dwell) {
    if (axis_words) Fail(dwell_column, "G4 (dwell) takes no axis words");
    const Word* p = take('P');
    if (!p) Fail(dwell_column, "G4 needs P, the dwell in seconds");
    if (p->value < 0) Fail(p->column, "a dwell cannot be negative");
    ToolpathMove move;
    move.kind = ToolpathKind::kDwell;
    move.dwell_s = p->value;
    move.line = line_;
    move.column = dwell_column;
    pending_.push_back(move);
  }
  if (groups.count(1)) motion_ = groups[1].first;
  const bool arc_words = words.count('I') || words.count('J') || words.count('K') || words.count('R');
  if (axis_words || (groups.count(1) && arc_words)) {
    if (motion_ < 0) Fail(first_axis_column, "axis words without a motion mode (G0, G1, G2, G3, G5, G5.1)");
    const int column = groups.count(1) ? groups[1].second : first_axis_column;
    Motion(motion_, column, words, target, axis_words);
    for (const char letter : {'I', 'J', 'K', 'R', 'P', 'Q'}) {
      if (words.count(letter) && (motion_ == 20 || motion_ == 30 || motion_ == 50 || motion_ == 51)) used[letter] = true;
    }
  }
  for (const auto& [letter, word] : words) {
    if (!used[letter]) Fail(word.column, std::string("the word ") + letter + " has nothing to use it in this block");
  }
  for (const auto& [kind, column] : after) {
    ToolpathMove move;
    move.kind = kind;
    move.line = line_;
    move.column = column;
    if (kind == ToolpathKind::kPause) {
      move.dwell_s = machine_.pause_s;
      notes_.push_back(file_ + ":" + std::to_string(line_) + ": M0/M1 pause: a dwell of " + Number(machine_.pause_s) + " s");
    }
    pending_.push_back(move);
  }
  if (end) ended_ = true;
}

void GcodeReader::Motion(int motion, int column, const std::map<char, Word>& words, const Point& target,
                         bool axis_words) {
  if (motion != 0 && !(feed_ > 0)) Fail(column, "no feed rate: set F before " + Code('G', motion));
  if (motion == 20 || motion == 30) return Arc(motion, column, words, target);
  if (motion == 50 || motion == 51) return Spline(motion, column, words, target);
  last_g5_offset_.reset();
  if (!axis_words) return;
  for (const char letter : {'I', 'J', 'K', 'R', 'P', 'Q'}) {
    if (words.count(letter)) Fail(words.at(letter).column, std::string("the word ") + letter + " has nothing to use it in a straight move");
  }
  CubicPiece piece;
  bool moves = false;
  for (int a = 0; a < machine_.axis_count; ++a) {
    piece.d[a] = position_[a];
    piece.c[a] = target[a] - position_[a];
    moves = moves || piece.c[a] != 0;
  }
  if (!moves) return;  // a move to where the machine is: nothing to do
  double linear = 0, all = 0;
  for (int i = 0; i < 6; ++i) {
    const int a = machine_.axis_of_letter[i];
    if (a < 0) continue;
    all += piece.c[a] * piece.c[a];
    if (i < 3) linear += piece.c[a] * piece.c[a];
  }
  // F is along the linear axes when any moves (LinuxCNC's rule), else along the rotary ones;
  // as a speed along the whole path it scales by the path's length over that length.
  const double feed = motion == 0 ? 0 : feed_ / 60 * (linear > 0 ? Scale() * std::sqrt(all / linear) : 1.0);
  Emit(motion == 0 ? ToolpathKind::kRapid : ToolpathKind::kFeed, {piece}, feed, column);
  position_ = target;
}

void GcodeReader::Arc(int motion, int column, const std::map<char, Word>& words, const Point& target) {
  // The plane's axes as G-code letters (0 X, 1 Y, 2 Z), and their offset words.
  const int first = plane_ == 170 ? 0 : (plane_ == 180 ? 2 : 1);
  const int second = plane_ == 170 ? 1 : (plane_ == 180 ? 0 : 2);
  const char offset_letter[3] = {'I', 'J', 'K'};
  const char* plane_name = plane_ == 170 ? "XY plane (G17)" : (plane_ == 180 ? "XZ plane (G18)" : "YZ plane (G19)");
  const int a1 = machine_.axis_of_letter[first], a2 = machine_.axis_of_letter[second];
  if (a1 < 0 || a2 < 0) Fail(column, std::string("an arc in the ") + plane_name + " needs both of its axes");
  const int normal = 3 - first - second;
  if (words.count(offset_letter[normal])) {
    Fail(words.at(offset_letter[normal]).column, std::string(1, offset_letter[normal]) + " is not a centre offset in the " + plane_name);
  }
  const bool has_r = words.count('R') > 0;
  const bool has_offsets = words.count(offset_letter[first]) || words.count(offset_letter[second]);
  if (has_r && has_offsets) Fail(words.at('R').column, "an arc takes R or centre offsets, not both");
  if (!has_r && !has_offsets) Fail(column, "an arc needs centre offsets (" + std::string(1, offset_letter[first]) + " " + offset_letter[second] + ") or R");
  const double s1 = position_[a1], s2 = position_[a2], e1 = target[a1], e2 = target[a2];
  const bool ccw = motion == 30;
  double c1 = 0, c2 = 0;
  if (has_r) {
    const Word& r_word = words.at('R');
    const double chord = std::hypot(e1 - s1, e2 - s2);
    if (chord == 0) Fail(r_word.column, "a full circle needs centre offsets, not R");
    double r = std::fabs(r_word.value) * Scale();
    if (r < chord / 2) {
      if (chord / 2 - r > 1e-6 * chord) Fail(r_word.column, "R " + Number(r_word.value) + " is too small to reach the end point");
      r = chord / 2;
    }
    const double h = std::sqrt(std::max(0.0, r * r - chord * chord / 4));
    const double side = (ccw ? 1.0 : -1.0) * (r_word.value > 0 ? 1.0 : -1.0);
    c1 = (s1 + e1) / 2 - side * h * (e2 - s2) / chord;
    c2 = (s2 + e2) / 2 + side * h * (e1 - s1) / chord;
  } else {
    const double o1 = words.count(offset_letter[first]) ? words.at(offset_letter[first]).value * Scale() : 0;
    const double o2 = words.count(offset_letter[second]) ? words.at(offset_letter[second]).value * Scale() : 0;
    c1 = absolute_arcs_ ? o1 : s1 + o1;
    c2 = absolute_arcs_ ? o2 : s2 + o2;
  }
  const double r0 = std::hypot(s1 - c1, s2 - c2), r1 = std::hypot(e1 - c1, e2 - c2);
  if (r0 == 0) Fail(column, "the arc's centre is its start point");
  const double slack = std::max((machine_.inches ? 0.002 / kMmPerInch : 0.002), 0.001 * r0);
  if (std::fabs(r1 - r0) > slack) {
    Fail(column, "the end point is " + Number(r1) + " from the centre but the start " + Number(r0) + ": not on one circle");
  }
  const double a0 = std::atan2(s2 - c2, s1 - c1), a_end = std::atan2(e2 - c2, e1 - c1);
  double sweep = ccw ? a_end - a0 : a0 - a_end;
  while (sweep <= 1e-12) sweep += 2 * kPi;
  while (sweep > 2 * kPi + 1e-12) sweep -= 2 * kPi;
  if (words.count('P')) {
    const Word& p = words.at('P');
    if (p.value < 1 || p.value != std::floor(p.value)) Fail(p.column, "P (the arc's turns) must be a whole number of at least 1");
    sweep += 2 * kPi * (p.value - 1);
  }
  if (words.count('Q')) Fail(words.at('Q').column, "the word Q has nothing to use it in an arc");
  ArcSpec spec;
  spec.axes = machine_.axis_count;
  spec.first = a1;
  spec.second = a2;
  spec.center_first = c1;
  spec.center_second = c2;
  spec.start = position_;
  spec.end = target;
  spec.sweep = ccw ? sweep : -sweep;
  double finest = 0;
  for (int a = 0; a < machine_.axis_count; ++a) {
    if (a == a1 || a == a2 || target[a] != position_[a]) finest = std::max(finest, machine_.counts_per_unit[a]);
  }
  std::vector<CubicPiece> pieces;
  try {
    pieces = ArcPieces(spec, kArcToleranceCounts / finest, kMaxToolpathPieces);
  } catch (const std::invalid_argument& e) {
    Fail(column, e.what());
  }
  // F along the linear path: the arc's length over the linear share, as for lines (by the ends).
  double linear = 0, all = 0;
  for (int i = 0; i < 6; ++i) {
    const int a = machine_.axis_of_letter[i];
    if (a < 0 || a == a1 || a == a2) continue;
    const double d = target[a] - position_[a];
    all += d * d;
    if (i < 3) linear += d * d;
  }
  const double arc_length = std::fabs(sweep) * (r0 + r1) / 2;
  const double ratio = std::sqrt((arc_length * arc_length + all) / (arc_length * arc_length + linear));
  last_g5_offset_.reset();
  Emit(ToolpathKind::kFeed, std::move(pieces), feed_ / 60 * Scale() * ratio, column);
  position_ = target;
}

void GcodeReader::Spline(int motion, int column, const std::map<char, Word>& words, const Point& target) {
  const char* name = motion == 50 ? "G5" : "G5.1";
  if (plane_ != 170) Fail(column, std::string(name) + " works in the XY plane (G17) only");
  const int x = machine_.axis_of_letter[0], y = machine_.axis_of_letter[1];
  if (x < 0 || y < 0) Fail(column, std::string(name) + " needs the X and Y axes");
  for (int a = 0; a < machine_.axis_count; ++a) {
    if (a != x && a != y && target[a] != position_[a]) Fail(column, std::string(name) + " moves X and Y only");
  }
  if (words.count('K') || words.count('R')) Fail(column, std::string(name) + " takes no K or R");
  const bool has_i = words.count('I'), has_j = words.count('J');
  if (has_i != has_j) Fail(column, std::string(name) + " needs both I and J, or neither");
  const double scale = Scale();
  Point p0 = position_, p3 = target, p1 = position_, p2 = target;
  if (motion == 50) {
    if (!words.count('P') || !words.count('Q')) Fail(column, "G5 needs P and Q (the offset of the end's control point)");
    double i = 0, j = 0;
    if (has_i) {
      i = words.at('I').value;
      j = words.at('J').value;
    } else {
      if (!last_g5_offset_) Fail(column, "the first G5 of a run needs I and J");
      i = -(*last_g5_offset_)[0];
      j = -(*last_g5_offset_)[1];
    }
    p1[x] += i * scale;
    p1[y] += j * scale;
    p2[x] += words.at('P').value * scale;
    p2[y] += words.at('Q').value * scale;
    last_g5_offset_ = std::array<double, 2>{words.at('P').value, words.at('Q').value};
  } else {
    if (!has_i) Fail(column, "G5.1 needs I and J (the offset of its control point)");
    if (words.count('P') || words.count('Q')) Fail(column, "G5.1 takes no P or Q");
    const double cx = position_[x] + words.at('I').value * scale, cy = position_[y] + words.at('J').value * scale;
    p1[x] = p0[x] + 2.0 / 3.0 * (cx - p0[x]);
    p1[y] = p0[y] + 2.0 / 3.0 * (cy - p0[y]);
    p2[x] = p3[x] + 2.0 / 3.0 * (cx - p3[x]);
    p2[y] = p3[y] + 2.0 / 3.0 * (cy - p3[y]);
    last_g5_offset_.reset();
  }
  const CubicPiece piece = BezierPiece(p0, p1, p2, p3, machine_.axis_count);
  bool moves = false;
  for (int a = 0; a < machine_.axis_count; ++a) moves = moves || piece.a[a] != 0 || piece.b[a] != 0 || piece.c[a] != 0;
  if (!moves) return;
  Emit(ToolpathKind::kFeed, {piece}, feed_ / 60 * scale, column);
  position_ = target;
}

}  // namespace glidepath::host
