// The binary through the shell (with its cross emulator, if any), under coreutils `timeout`.
#include "cli_runner.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

namespace glidepath::cli_testing {

namespace fs = std::filesystem;

fs::path TestWorkDir(const std::string& root) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(GLIDEPATH_BINARY_DIR) / root / (std::string(test->test_suite_name()) + "." + test->name());
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

fs::path WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

CliRun RunGlidepath(const std::string& args, const fs::path& work) {
  fs::create_directories(work);
  const fs::path out = work / "stdout.txt", err = work / "stderr.txt";
  const std::string command = "timeout -k 5 " + std::to_string(kCliTimeoutSeconds) + " " + GLIDEPATH_CLI + " " + args +
                              " >" + out.string() + " 2>" + err.string();
  const int raw = std::system(command.c_str());
  CliRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = Slurp(out);
  run.err = Slurp(err);
  return run;
}

}  // namespace glidepath::cli_testing
