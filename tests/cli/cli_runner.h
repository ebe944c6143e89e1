// Running the `glidepath` binary from a test: a work directory per test, stdout and stderr kept.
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

}  // namespace glidepath::cli_testing
