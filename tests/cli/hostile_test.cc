// Hostile runs through the binary, each measured: exit status, one error line, nothing
// half-written, the child's peak RSS (getrusage) and a wall-time bound. Endless and special
// files, huge inputs, two runs into one directory, full disks and closed stdout, control
// characters, and command lines a user gets wrong.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace glidepath::cli_testing;

// Generous bounds: a refusal takes milliseconds and about 20 MiB (a sanitizer build more); these
// catch a read of /dev/zero (2 GB and growing), a hang on a FIFO or a parse of a million points
// (610 MiB and 8 s before), not a slow machine.
constexpr double kRefusalSeconds = 20;
constexpr long kRefusalRssKib = 256 * 1024;

fs::path Work() { return TestWorkDir("hostile_cli_work"); }
fs::path Write(const std::string& name, const std::string& text) { return WriteText(Work() / name, text); }
MeasuredRun Measured(const std::string& args, double timeout_s = 60) { return RunGlidepathMeasured(args, Work(), timeout_s); }

std::size_t Lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

// Exit 2, one line starting `glidepath: error: PREFIX` and holding `detail`, fast and small.
void ExpectQuickRefusal(const MeasuredRun& run, const std::string& prefix, const std::string& detail, const std::string& what) {
  EXPECT_EQ(run.status, 2) << what << "\n" << run.err;
  EXPECT_EQ(run.err.rfind("glidepath: error: " + prefix, 0), 0u) << what << ": " << run.err;
  EXPECT_NE(run.err.find(detail), std::string::npos) << what << ": expected \"" << detail << "\" in " << run.err;
  EXPECT_EQ(Lines(run.err), 1u) << what << ": " << run.err;
  EXPECT_LT(run.wall_s, kRefusalSeconds) << what;
  EXPECT_LT(run.peak_rss_kib, kRefusalRssKib) << what;
}

json Scenario(double duration_s, uint32_t tick_hz = 1000) {
  return json{{"tick_hz", tick_hz},
              {"axes", json::array({{{"name", "x"}, {"unit", "mm"}, {"counts_per_unit", 100}, {"a_max", 5000}},
                                    {{"name", "y"}, {"unit", "mm"}, {"counts_per_unit", 100}, {"a_max", 5000}}})},
              {"moves", json::array({{{"path", {{"type", "polyline"}, {"points", json::array({json::array({0, 0}), json::array({100, 50})})}}},
                                      {"profile", {{"type", "ease"}, {"k1", 0.3}, {"k2", 0.7}, {"duration_s", duration_s}}}}})}};
}

bool EmptyOrMissing(const fs::path& dir) { return !fs::exists(dir) || fs::is_empty(dir); }

TEST(HostileRuns, EndlessAndSpecialFilesAreRefusedAtOnce) {
  const fs::path scenario = Write("good.json", Scenario(1).dump());
  const fs::path fifo = Work() / "fifo";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path out = Work() / "out";
  fs::remove_all(out);
  ExpectQuickRefusal(Measured("plan /dev/zero -o " + out.string()), "/dev/zero: ", "not a regular file", "plan /dev/zero");
  ExpectQuickRefusal(Measured("plan /dev/urandom -o " + out.string()), "/dev/urandom: ", "not a regular file", "plan /dev/urandom");
  ExpectQuickRefusal(Measured("stream /dev/zero -o " + out.string()), "/dev/zero: ", "not a regular file", "stream /dev/zero");
  ExpectQuickRefusal(Measured("sim " + fifo.string() + " -o " + out.string()), fifo.string() + ": ", "FIFO", "a FIFO with no writer");
  ExpectQuickRefusal(Measured("stream " + Work().string() + " -o " + out.string()), Work().string() + ": ", "a directory",
                     "stream of a directory");
  ExpectQuickRefusal(Measured("length /dev/zero"), "/dev/zero: ", "not a regular file", "length /dev/zero");
  ExpectQuickRefusal(Measured("run " + scenario.string() + " --driver modbus:/dev/zero"), "/dev/zero: ", "not a regular file",
                     "a Modbus map from /dev/zero");
  // Standard input is bounded the same way.
  ExpectQuickRefusal(Measured("plan - -o " + out.string() + " </dev/zero"), "-: ", "larger than the limit of 67108864 bytes",
                     "plan - < /dev/zero");
  EXPECT_TRUE(EmptyOrMissing(out));
}

TEST(HostileRuns, FilesPastTheLimitAreRefusedBeforeTheyAreRead) {
  const fs::path huge = Work() / "huge.json";
  { std::ofstream(huge) << "{}"; }
  fs::resize_file(huge, (std::uintmax_t{64} << 20) + 1);  // sparse: costs no disk
  ExpectQuickRefusal(Measured("plan " + huge.string() + " -o " + (Work() / "out").string()), huge.string() + ": ",
                     "larger than the limit of 67108864 bytes", "a 64 MiB + 1 scenario");
  fs::remove(huge);
}

// A million points: refused as they are parsed, by every command alike, in bounded memory.
TEST(HostileRuns, AMillionPiecePolylineIsRefusedWhileParsingByEveryCommand) {
  std::string text = R"({"tick_hz": 1000, "axes": [{"name": "x", "counts_per_unit": 100}, {"name": "y", "counts_per_unit": 100}],
    "moves": [{"profile": {"type": "constant", "duration_s": 10}, "path": {"type": "polyline", "points": [)";
  for (int i = 0; i <= 1000000; ++i) text += (i ? ",[" : "[") + std::to_string(i) + "," + std::to_string(i % 7) + "]";
  text += "]}}]}";
  const fs::path file = Write("million.json", text);
  const fs::path out = Work() / "out";
  for (const std::string& command : {"plan " + file.string() + " -o " + out.string(), "sim " + file.string() + " -o " + out.string(),
                                     "length " + file.string(), "compare " + file.string()}) {
    ExpectQuickRefusal(Measured(command), file.string() + ": /moves/0/path/points: ", "more than 24577 elements", command);
  }
  EXPECT_TRUE(EmptyOrMissing(out));
}

TEST(HostileRuns, NulBytesInTextAreNamed) {
  const fs::path file = Write("nul.json", Scenario(1).dump() + std::string("\0garbage", 8));
  ExpectQuickRefusal(Measured("length " + file.string()), file.string() + ": ", "a NUL byte at line 1", "NUL after valid JSON");
}

// Two sims into one directory: the second is refused while the first holds the lock, and the
// first's files are whole.
TEST(HostileRuns, TwoRunsIntoOneDirectoryTheSecondIsRefused) {
  const fs::path scenario = Write("long.json", Scenario(60, 10000).dump());
  const fs::path out = Work() / "shared";
  fs::remove_all(out);
  BackgroundGlidepath first(
      "sim " + scenario.string() + " -o " + out.string() + " --outputs setpoints,summary",
      Work() / "first");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out / ".glidepath.lock") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const MeasuredRun second = RunGlidepathMeasured("sim " + scenario.string() + " -o " + out.string(), Work() / "second", 120);
  const MeasuredRun done = first.Wait(240);
  ASSERT_EQ(done.status, 0) << done.err;
  ExpectQuickRefusal(second, out.string() + ": ", "in use by another glidepath run", "the second run");
  const json summary = json::parse(Slurp(out / "summary.json"));
  std::ifstream csv(out / "setpoints.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "tick,time_s,x,y");
  uint64_t rows = 0;
  while (std::getline(csv, line)) {
    ASSERT_EQ(line.rfind(std::to_string(rows) + ",", 0), 0u) << "row " << rows << ": " << line;
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), 3) << line;
    ++rows;
  }
  EXPECT_EQ(rows, summary["ticks"].get<uint64_t>());
  for (const fs::directory_entry& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().filename().string()[0], '.') << "left behind: " << entry.path();
  }
}

TEST(HostileRuns, StalePartialsOfADeadRunAreRemovedAtStart) {
  const fs::path scenario = Write("good.json", Scenario(1).dump());
  const fs::path out = Work() / "stale";
  fs::remove_all(out);
  WriteText(out / ".trace.csv.partial.Ab12Cd", std::string(1 << 16, 'x'));
  WriteText(out / ".setpoints.csv.partial", "old style");
  WriteText(out / ".keep", "not ours");
  const MeasuredRun run = Measured("plan " + scenario.string() + " -o " + out.string());
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_FALSE(fs::exists(out / ".trace.csv.partial.Ab12Cd"));
  EXPECT_FALSE(fs::exists(out / ".setpoints.csv.partial"));
  EXPECT_TRUE(fs::exists(out / ".keep"));
  EXPECT_FALSE(fs::exists(out / ".glidepath.lock"));
}

TEST(HostileRuns, ATargetThatIsADirectoryLeavesTheOldFilesAlone) {
  const fs::path scenario = Write("good.json", Scenario(1).dump());
  const fs::path out = Work() / "blocked";
  fs::remove_all(out);
  fs::create_directories(out / "report.json");
  WriteText(out / "plan.bin", "old plan");
  const MeasuredRun run = Measured("plan " + scenario.string() + " -o " + out.string());
  ExpectQuickRefusal(run, (out / "report.json").string() + ": ", "is a directory", "report.json a directory");
  EXPECT_EQ(Slurp(out / "plan.bin"), "old plan");
  EXPECT_FALSE(fs::exists(out / "plan.h"));
  std::size_t entries = 0;
  for (auto it = fs::directory_iterator(out); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, 2u);  // report.json/ and plan.bin: no temporaries, no lock
}

TEST(HostileRuns, AFullStdoutIsAnError) {
  const fs::path scenario = Write("good.json", Scenario(1).dump());
  const MeasuredRun run = Measured("length " + scenario.string() + " >/dev/full");
  EXPECT_NE(run.status, 0);
  EXPECT_NE(run.err.find("glidepath: error: <stdout>: cannot write: No space left on device"), std::string::npos) << run.err;
}

// ulimit -f stands in for a full disk: the first file that cannot be written is named with
// the reason, and nothing is left.
TEST(HostileRuns, AWriteFailureNamesTheFileAndTheReason) {
  const fs::path scenario = Write("long.json", Scenario(20, 10000).dump());
  const fs::path out = Work() / "full";
  fs::remove_all(out);
  const MeasuredRun run = BackgroundGlidepath("sim " + scenario.string() + " -o " + out.string() +
                                                  " --outputs trace,summary",
                                              Work(), "ulimit -f 2048; ")
                              .Wait(120);
  ExpectQuickRefusal(run, (out / "trace.csv").string() + ": ", "cannot write: File too large", "trace.csv past ulimit -f");
  EXPECT_TRUE(EmptyOrMissing(out));
}

// Outside text with control characters never reaches an output raw: stderr stays one line,
// plot.svg holds no control character (XML 1.0 allows only tab and newlines).
TEST(HostileRuns, ControlCharactersAreEscapedInEveryOutput) {
  json scenario = Scenario(2);
  scenario["axes"][0]["unit"] = std::string("m\0m", 3);
  scenario["faults"] = json::array({{{"at_s", 1.0}, {"type", "drive_error"}, {"axis", "x"},
                                     {"message", std::string("E.21\n\x1b[31mred\0cut", 17)}}});
  const fs::path file = Write("control.json", scenario.dump());
  const fs::path out = Work() / "control";
  fs::remove_all(out);
  const MeasuredRun run = Measured("sim " + file.string() + " -o " + out.string());
  EXPECT_EQ(run.status, 4) << run.err;
  EXPECT_EQ(Lines(run.err), 1u) << run.err;
  EXPECT_NE(run.err.find("E.21\\n\\x1b[31mred\\x00cut"), std::string::npos) << run.err;
  for (const char* name : {"plot.svg", "trace.csv", "setpoints.csv"}) {
    const std::string text = Slurp(out / name);
    ASSERT_FALSE(text.empty()) << name;
    const bool clean = std::none_of(text.begin(), text.end(), [](char c) {
      const auto byte = static_cast<unsigned char>(c);
      return (byte < 0x20 && c != '\n' && c != '\t' && c != '\r') || byte == 0x7f;
    });
    EXPECT_TRUE(clean) << name << " holds a control character";
  }
  EXPECT_NE(Slurp(out / "plot.svg").find("m\\x00m"), std::string::npos);
}

TEST(HostileRuns, CommandLineMistakesFollowTheErrorForm) {
  const fs::path scenario = Write("good.json", Scenario(1).dump());
  const fs::path out = Work() / "flags";
  fs::remove_all(out);
  ExpectQuickRefusal(Measured("frobnicate"), "frobnicate: ", "unknown command (the commands: plan, sim", "unknown command");
  ExpectQuickRefusal(Measured("plan " + scenario.string() + " -o " + out.string() + " --tick-hz 0x3e8"), "--tick-hz: ",
                     "\"0x3e8\" is not a whole number", "hex tick rate");
  ExpectQuickRefusal(Measured("plan " + scenario.string() + " -o " + out.string() + " --tick-hz abc"), "--tick-hz: ",
                     "\"abc\" is not a whole number", "tick rate abc");
  ExpectQuickRefusal(Measured("sim " + scenario.string() + " -o " + out.string() + " --realtime=2"), "--realtime: ",
                     "a flag takes no value", "a flag given a value");
  ExpectQuickRefusal(Measured("plan " + scenario.string()), "plan: ", "--output is required", "no -o");
  ExpectQuickRefusal(Measured("sim " + scenario.string() + " -o " + out.string() + " --trace-every 0"), "--trace-every: ",
                     "\"0\" is not a whole number from 1", "--trace-every 0");
  ExpectQuickRefusal(Measured("sim " + scenario.string() + " -o " + out.string() + " --outputs summary,bogus"), "--outputs: ",
                     "\"bogus\" is not an output", "unknown output");
  ExpectQuickRefusal(Measured("stream " + (Work() / "missing.bin").string() + " -o " + out.string()),
                     (Work() / "missing.bin").string() + ": ", "cannot open: No such file or directory", "stream of a missing file");
  EXPECT_TRUE(EmptyOrMissing(out));
}

// --max-late-ms reads decimal digits only, as --tick-hz does (CLI11 read "0x10" as 16, "+5" as 5).
TEST(HostileRuns, MaxLateMsRefusesHexAndSignsLikeTickHz) {
  const fs::path scenario = Write("good.json", Scenario(1).dump());
  const fs::path out = Work() / "late";
  fs::remove_all(out);
  for (const char* text : {"0x10", "+5", "-5", "1e1", "5.5", "4294967296"}) {
    const std::string quoted =
        std::string("\"") + text + "\" is not a whole number from 0 to 4294967295";
    ExpectQuickRefusal(Measured("run " + scenario.string() + " --max-late-ms " + text),
                       "--max-late-ms: ", quoted, std::string("run --max-late-ms ") + text);
    ExpectQuickRefusal(Measured("sim " + scenario.string() + " -o " + out.string() +
                                " --realtime --max-late-ms " + text),
                       "--max-late-ms: ", quoted,
                       std::string("sim --realtime --max-late-ms ") + text);
  }
  EXPECT_TRUE(EmptyOrMissing(out));
}

// Exit 1 means a bug: paths a method cannot measure are the input's problem (exit 2).
TEST(HostileRuns, InputProblemsAreNeverInternalErrors) {
  const json axes = json::array({{{"name", "x"}, {"counts_per_unit", 1000}}, {{"name", "y"}, {"counts_per_unit", 1000}},
                                 {{"name", "z"}, {"counts_per_unit", 1000}}});
  const json profile = {{"type", "constant"}, {"duration_s", 10}};
  json far = {{"tick_hz", 1000}, {"axes", axes}, {"moves", json::array({{{"profile", profile},
      {"path", {{"type", "bezier"}, {"points", json::parse("[[0,0,0],[1e6,0,0],[0,1e6,0],[1e6,1e6,1e6]]")}}}}})}};
  const fs::path far_file = Write("far_bezier.json", far.dump());
  ExpectQuickRefusal(Measured("compare " + far_file.string()), far_file.string() + ": /moves/0/path: ",
                     "cannot compare the arc-length methods on this path", "compare on a Bezier with points 1e6 apart");
  far["moves"][0]["path"]["points"] = json::parse("[[0,0,0],[1e6,1e6,1e6],[2e6,2e6,2e6],[3e6,3e6,3000000.001]]");
  const fs::path range_file = Write("range_bezier.json", far.dump());
  ExpectQuickRefusal(Measured("compare " + range_file.string()), range_file.string() + ": /moves/0/path: ",
                     "int32 count range", "compare on a curve beyond the count range");
}

TEST(HostileRuns, OutputsAndTraceEveryChooseWhatIsWritten) {
  const fs::path scenario = Write("good.json", Scenario(2).dump());
  const fs::path out = Work() / "chosen";
  fs::remove_all(out);
  MeasuredRun run = Measured("sim " + scenario.string() + " -o " + out.string() + " --outputs summary,plot");
  ASSERT_EQ(run.status, 0) << run.err;
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(out)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"plot.svg", "summary.json"}));
  EXPECT_NE(run.out.find("wrote " + (out / "summary.json").string() + ", " + (out / "plot.svg").string() + "\n"), std::string::npos)
      << run.out;

  fs::remove_all(out);
  run = Measured("sim " + scenario.string() + " -o " + out.string() + " --outputs trace,setpoints --trace-every 10");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string trace = Slurp(out / "trace.csv");
  // 2001 ticks: ticks 0, 10, ..., 2000 (201 rows), and the first finished tick; plus the header.
  EXPECT_LE(Lines(trace), 1u + 201u + 2u);
  EXPECT_GE(Lines(trace), 1u + 201u);
  EXPECT_EQ(Lines(Slurp(out / "setpoints.csv")), 1u + 2001u);
  EXPECT_NE(trace.find("\n10,0.010000,"), std::string::npos);
  EXPECT_EQ(trace.find("\n11,"), std::string::npos);
}

// An exact cusp in 3-D at u = 1/2, (t^2, t^3, 2 t^3) with t = u - 1/2 in cubic form, with
// `profile`.
json ThreeDCusp(double counts_per_unit, const json& profile) {
  json axes = json::array();
  for (const char* name : {"x", "y", "z"}) {
    axes.push_back(
        {{"name", name}, {"counts_per_unit", counts_per_unit}, {"v_max", 1}, {"a_max", 10}});
  }
  const json piece = {
      {"a", {0, 1, 2}}, {"b", {1, -1.5, -3}}, {"c", {-1, 0.75, 1.5}}, {"d", {0.25, -0.125, -0.25}}};
  return {{"tick_hz", 1000},
          {"axes", axes},
          {"moves", {{{"path", {{"type", "cubic"}, {"pieces", {piece}}}}, {"profile", profile}}}}};
}

// Every refinement loop ends in seconds: `sim` of the 3-D cusp at 1e8 counts per unit ran over
// five minutes (the arc table's span halving), and an `optimal` move over it ran 4 to 5 minutes
// at any resolution (its grid refined to 2^19 intervals on a grid without motion, then merged).
TEST(HostileRuns, RefinementOverACuspEndsInSeconds) {
  const json ease = {{"type", "ease"}, {"k1", 0.2}, {"k2", 0.8}, {"duration_s", 5}};
  const json optimal = {{"type", "optimal"}};
  const fs::path out = Work() / "cusp_out";
  for (const json& profile : {ease, optimal}) {
    const std::string type = profile["type"];
    fs::remove_all(out);
    const fs::path sharp = Write("cusp_1e8_" + type + ".json", ThreeDCusp(1e8, profile).dump());
    ExpectQuickRefusal(Measured("sim " + sharp.string() + " -o " + out.string()),
                       sharp.string() + ": /moves/0/path: ", "samples to tabulate",
                       "sim of the 3-D cusp at 1e8 counts per unit, " + type);
    EXPECT_TRUE(EmptyOrMissing(out));
  }
  for (const double counts_per_unit : {1e3, 1e7}) {
    const fs::path file = Write("cusp_optimal.json", ThreeDCusp(counts_per_unit, optimal).dump());
    fs::remove_all(out);
    const MeasuredRun run =
        Measured("sim " + file.string() + " -o " + out.string() + " --outputs summary");
    EXPECT_EQ(run.status, 0) << counts_per_unit << ": " << run.err;
    EXPECT_LT(run.wall_s, kRefusalSeconds) << counts_per_unit;
    EXPECT_NE(run.out.find("certified"), std::string::npos) << run.out;
  }
}

}  // namespace
