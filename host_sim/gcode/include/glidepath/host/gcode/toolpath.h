// The G-code reader: a program streamed block by block into toolpath moves in machine units.
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/host/gcode/block.h"
#include "glidepath/host/geometry/path.h"

namespace glidepath::host {

// What the reader needs of the machine: which axis each letter drives, the linear unit, where
// it stands at the start, the G64 default and the M0/M1 pause.
struct GcodeMachine {
  int axis_count = 0;
  std::array<int, 6> axis_of_letter{{-1, -1, -1, -1, -1, -1}};  // X Y Z A B C -> axis, or -1
  std::vector<double> counts_per_unit;  // per axis: the arcs' tolerance is in counts
  bool inches = false;       // the linear axes' unit: "in" (else "mm")
  Point start{};             // machine units
  double blend = 0.01;       // G64 without P, machine units
  double pause_s = 0;        // M0, M1
  std::vector<std::optional<double>> min, max;  // per axis: a path leaving them is an error at its line
};

enum class ToolpathKind { kRapid, kFeed, kDwell, kTrigger, kPause };

// One toolpath move. Rapid and feed moves carry the path; the others happen at rest.
struct ToolpathMove {
  ToolpathKind kind = ToolpathKind::kFeed;
  std::vector<CubicPiece> pieces;  // rapid, feed: machine units, the machine's axis order
  double feed = 0;                 // feed: units/s along the linear axes' path (or the rotary's)
  std::optional<double> blend;     // rapid, feed: G64's tolerance (machine units); nullopt: exact stop
  double dwell_s = 0;              // dwell, pause
  int line = 0;
  int column = 0;                  // of the word that made it
};

// The most cubic pieces one toolpath move may have (the planner's move capacity).
inline constexpr std::size_t kMaxToolpathPieces = 8192;

// Reads a program one block at a time: memory holds the modal state and at most one block's
// moves, whatever the program's length. Throws InputError("FILE:LINE:COLUMN", "", message) (see
// GcodeFail) for a malformed line (ParseBlock), an unsupported G or M code, a word twice in a
// block or two of one modal group, an axis the machine lacks, a word nothing uses, motion
// without a motion mode or a feed, an arc that cannot be made (radius or centre words wrong for
// the plane, end radius off by more than 0.002 mm and 0.1 %, R too small, a full circle by R),
// G5/G5.1 outside G17 or without their words, G4 without P or with axis words, negative values
// where they mean nothing, a line longer than kMaxBlockLength.
class GcodeReader {
 public:
  GcodeReader(std::istream& in, std::string file, const GcodeMachine& machine);

  // The next move, or nullopt once the program has ended (M2, M30 or the end of the file; nothing
  // after M2/M30 is read).
  std::optional<ToolpathMove> Next();
  // One note per kind of word accepted and ignored (spindle, coolant, tool, comments, ...), and
  // per pause, in the order first seen.
  const std::vector<std::string>& notes() const { return notes_; }
  int line() const { return line_; }

 private:
  void ReadBlock(const Block& block);
  bool ReadLine(std::string& text);
  void Motion(int motion, int column, const std::map<char, Word>& words, const Point& target, bool axis_words);
  void Arc(int motion, int column, const std::map<char, Word>& words, const Point& target);
  void Spline(int motion, int column, const std::map<char, Word>& words, const Point& target);
  void Emit(ToolpathKind kind, std::vector<CubicPiece> pieces, double feed_units_s, int column);
  double Scale() const;
  void Note(const std::string& key, const std::string& text);
  [[noreturn]] void Fail(int column, const std::string& message) const;

  std::istream& in_;
  std::string file_;
  GcodeMachine machine_;
  int line_ = 0;
  bool ended_ = false;
  std::deque<ToolpathMove> pending_;
  std::vector<std::string> notes_;
  std::map<std::string, bool> noted_;
  // Modal state.
  Point position_{};
  int motion_ = -1;  // tenths: 0, 10, 20, 30, 50, 51; -1 none yet
  int plane_ = 170;
  bool program_inches_ = false;
  bool absolute_ = true;
  bool absolute_arcs_ = false;
  std::optional<double> blend_;
  double feed_ = 0;  // program units per minute
  std::optional<std::array<double, 2>> last_g5_offset_;  // P Q of the G5 before, for I J omitted
};

}  // namespace glidepath::host
