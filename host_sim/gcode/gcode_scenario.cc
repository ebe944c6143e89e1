// ReadGcodeScenario: the reader's moves to scenario moves, one move held back to take its dwells.
#include "glidepath/host/gcode/gcode_scenario.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

#include "glidepath/common/input_error.h"
#include "glidepath/common/message_text.h"
#include "glidepath/host/scenario/json_input.h"

namespace glidepath::host {

using nlohmann::json;

namespace {

json PieceJson(const CubicPiece& piece, int axes) {
  json a = json::array(), b = json::array(), c = json::array(), d = json::array();
  for (int i = 0; i < axes; ++i) {
    a.push_back(piece.a[i]);
    b.push_back(piece.b[i]);
    c.push_back(piece.c[i]);
    d.push_back(piece.d[i]);
  }
  return {{"a", a}, {"b", b}, {"c", c}, {"d", d}};
}

}  // namespace

json ScenarioMoveOf(const ToolpathMove& motion, const Machine& machine) {
  const int axes = machine.gcode.axis_count;
  json pieces = json::array();
  for (const CubicPiece& piece : motion.pieces) pieces.push_back(PieceJson(piece, axes));
  // The fastest feed the axes allow (issue 13), capped by F; a rapid only by the axes' limits.
  json profile = {{"type", "optimal"}};
  if (motion.kind == ToolpathKind::kFeed) profile["v_path"] = motion.feed;
  json move = {{"path", {{"type", "cubic"}, {"pieces", pieces}}}, {"profile", profile}};
  if (motion.blend) move["blend"] = *motion.blend;  // G64 [P]; G61 and G61.1 stop exactly
  return move;
}

bool IsGcodeFile(const std::string& file) {
  const std::size_t dot = file.rfind('.');
  if (dot == std::string::npos || file.find('/', dot) != std::string::npos) return false;
  std::string ext = file.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "ngc" || ext == "nc" || ext == "gcode" || ext == "g" || ext == "tap";
}

namespace {

// Holds back the latest move so that the dwells and triggers after it can join it.
class Assembler {
 public:
  Assembler(const std::string& file, const Machine& machine, GcodeScenario& out, bool keep_json)
      : file_(file), machine_(machine), out_(out), keep_json_(keep_json) {}

  void Add(const ToolpathMove& move) {
    if (move.kind == ToolpathKind::kRapid || move.kind == ToolpathKind::kFeed) {
      Flush();
      pending_ = ScenarioMoveOf(move, machine_);
      line_ = move.line;
      column_ = move.column;
      return;
    }
    const std::string where = file_ + ":" + std::to_string(move.line);
    if (pending_.is_null()) {
      out_.notes.push_back(where + ": " + (move.kind == ToolpathKind::kTrigger ? "M240" : "a dwell") +
                           " before any motion has no move to hold: dropped");
      return;
    }
    double dwell = pending_.value("dwell_s", 0.0);
    if (move.kind == ToolpathKind::kTrigger) {
      if (pending_.contains("trigger_pulse_s")) {
        GcodeFail(file_, move.line, move.column, "M240: the camera was triggered at this stop already; a move must come between two triggers");
      }
      pending_["trigger_pulse_s"] = machine_.trigger_pulse_s;
      dwell += machine_.trigger_pulse_s;
    } else {
      dwell += move.dwell_s;
    }
    pending_["dwell_s"] = dwell;
  }

  void Flush() {
    if (pending_.is_null()) return;
    const std::size_t index = out_.scenario.moves.size();
    try {
      MoveSpec spec = ParseMove(pending_, machine_.scenario.file, JsonPointerAppend("/moves", index),
                                machine_.gcode.axis_count, machine_.scenario.tick_hz);
      AppendMove(out_.scenario, std::move(spec));
    } catch (const InputError& e) {
      GcodeFail(file_, line_, column_, e.message());
    }
    out_.scenario.move_sources.push_back({line_, column_});
    if (keep_json_) out_.moves_json.push_back(pending_);
    pending_ = json();
  }

 private:
  const std::string& file_;
  const Machine& machine_;
  GcodeScenario& out_;
  bool keep_json_;
  json pending_;
  int line_ = 0, column_ = 0;
};

}  // namespace

GcodeScenario ReadGcodeScenario(const std::string& program_file, const Machine& machine, bool keep_json) {
  std::ifstream in(program_file, std::ios::binary);
  if (!in) throw InputError(program_file, "", "cannot open");
  GcodeScenario out;
  out.scenario = machine.scenario;
  out.scenario.file = program_file;
  out.moves_json = json::array();
  GcodeReader reader(in, program_file, machine.gcode);
  Assembler assembler(program_file, machine, out, keep_json);
  while (const std::optional<ToolpathMove> move = reader.Next()) assembler.Add(*move);
  if (in.bad()) throw InputError(program_file, "", "cannot read");
  assembler.Flush();
  if (out.scenario.moves.empty()) throw InputError(program_file, "", "the program moves nothing");
  std::vector<std::string> notes = reader.notes();
  notes.insert(notes.end(), out.notes.begin(), out.notes.end());
  out.notes = std::move(notes);
  return out;
}

}  // namespace glidepath::host
