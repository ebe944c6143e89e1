// Running the `glidepath` binary from a test: a work directory per test, stdout and stderr kept;
// optionally measured (peak RSS, wall time) and started in the background.
#pragma once

#include <filesystem>
#include <string>

namespace glidepath::cli_testing {

struct CliRun {
  int status = -1;  // the exit status; kCliTimedOut when it had to be killed
  std::string out, err;
};

// What RunGlidepath reports for a run that outlived kCliTimeoutSeconds (coreutils timeout's 124).
inline constexpr int kCliTimedOut = 124;
inline constexpr int kCliTimeoutSeconds = 120;

// GLIDEPATH_BINARY_DIR/ROOT/SUITE.TEST, created: one per test, since ctest runs each test in its
// own process, in parallel.
std::filesystem::path TestWorkDir(const std::string& root);

std::string Slurp(const std::filesystem::path& path);
// Writes `text` to `path` (binary) and returns `path`.
std::filesystem::path WriteText(const std::filesystem::path& path, const std::string& text);

// Runs `glidepath ARGS` through the shell, its stdout and stderr captured in files under `work`,
// killed after kCliTimeoutSeconds so that a hung run fails its test instead of the whole suite.
CliRun RunGlidepath(const std::string& args, const std::filesystem::path& work);

// A run with its cost: the child's peak resident set (getrusage through wait4, so it is the
// binary's own: the shell execs it) and its wall time.
struct MeasuredRun : CliRun {
  double wall_s = 0;
  long peak_rss_kib = 0;
};

// `glidepath ARGS` started in the background as a child of the test, `exec`ed by sh (so signals
// reach the binary and the rusage is its own), its stdout and stderr in files under `work`: for
// two runs at once, signals, or a run measured. `shell_prefix` runs in the shell first
// ("ulimit -f 2048; "), and the binary inherits it; a redirection in ARGS (">/dev/full") wins
// over the files.
class BackgroundGlidepath {
 public:
  BackgroundGlidepath(const std::string& args, const std::filesystem::path& work,
                      const std::string& shell_prefix = "");
  ~BackgroundGlidepath();  // kills the child if it still runs
  BackgroundGlidepath(const BackgroundGlidepath&) = delete;
  BackgroundGlidepath& operator=(const BackgroundGlidepath&) = delete;

  // Waits until stdout holds `text`; false after `timeout_ms` or when the child ended first.
  bool WaitForOutput(const std::string& text, int timeout_ms);
  void Signal(int signal);
  // Waits for the end, killing the child after `timeout_s` from its start (status kCliTimedOut);
  // with its peak RSS and wall time.
  MeasuredRun Wait(double timeout_s = kCliTimeoutSeconds);

 private:
  int pid_ = -1;
  std::filesystem::path out_, err_;
  double started_s_ = 0;
};

// Started and waited for at once.
MeasuredRun RunGlidepathMeasured(const std::string& args, const std::filesystem::path& work,
                                 double timeout_s);

}  // namespace glidepath::cli_testing
