// The binary through the shell (with its cross emulator, if any), under coreutils `timeout`.
#include "cli_runner.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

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

namespace {

double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

BackgroundGlidepath::BackgroundGlidepath(const std::string& args, const fs::path& work,
                                         const std::string& shell_prefix)
    : out_(work / "stdout.txt"), err_(work / "stderr.txt") {
  fs::create_directories(work);
  // The files first, so that a redirection in `args` (">/dev/full") wins over them.
  const std::string command = shell_prefix + "exec " + GLIDEPATH_CLI + " >" + out_.string() +
                              " 2>" + err_.string() + " " + args;
  started_s_ = NowSeconds();
  pid_ = ::fork();
  if (pid_ == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
}

BackgroundGlidepath::~BackgroundGlidepath() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
}

bool BackgroundGlidepath::WaitForOutput(const std::string& text, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < deadline) {
    if (Slurp(out_).find(text) != std::string::npos) return true;
    siginfo_t ended{};  // WNOWAIT: the status stays for Wait()
    if (pid_ <= 0 || (waitid(P_PID, static_cast<id_t>(pid_), &ended, WEXITED | WNOHANG | WNOWAIT) == 0 && ended.si_pid != 0)) {
      return Slurp(out_).find(text) != std::string::npos;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

void BackgroundGlidepath::Signal(int signal) {
  if (pid_ > 0) ::kill(pid_, signal);
}

MeasuredRun BackgroundGlidepath::Wait(double timeout_s) {
  MeasuredRun run;
  int raw = 0;
  struct rusage usage {};
  bool killed = false;
  while (pid_ > 0) {
    const pid_t done = ::wait4(pid_, &raw, killed ? 0 : WNOHANG, &usage);
    if (done == pid_) break;
    if (!killed && NowSeconds() - started_s_ > timeout_s) {
      ::kill(pid_, SIGKILL);
      killed = true;
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (pid_ > 0) {
    run.wall_s = NowSeconds() - started_s_;
    run.peak_rss_kib = usage.ru_maxrss;  // Linux: KiB
    run.status = killed ? kCliTimedOut : WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    pid_ = -1;
  }
  run.out = Slurp(out_);
  run.err = Slurp(err_);
  return run;
}

MeasuredRun RunGlidepathMeasured(const std::string& args, const fs::path& work, double timeout_s) {
  return BackgroundGlidepath(args, work).Wait(timeout_s);
}

}  // namespace glidepath::cli_testing
