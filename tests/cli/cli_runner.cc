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

StartedRun StartGlidepath(const std::string& args, const fs::path& work, const std::string& shell_prefix) {
  fs::create_directories(work);
  // The files first, so that a redirection in `args` (">/dev/full") wins over them.
  const std::string command = shell_prefix + "exec " + GLIDEPATH_CLI + " >" + (work / "stdout.txt").string() + " 2>" +
                              (work / "stderr.txt").string() + " " + args;
  StartedRun run;
  run.work = work;
  run.started_s = NowSeconds();
  run.pid = ::fork();
  if (run.pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return run;
}

MeasuredRun WaitGlidepath(const StartedRun& started, double timeout_s) {
  MeasuredRun run;
  int raw = 0;
  struct rusage usage {};
  bool killed = false;
  for (;;) {
    const pid_t done = ::wait4(started.pid, &raw, killed ? 0 : WNOHANG, &usage);
    if (done == started.pid) break;
    if (!killed && NowSeconds() - started.started_s > timeout_s) {
      ::kill(started.pid, SIGKILL);
      killed = true;
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  run.wall_s = NowSeconds() - started.started_s;
  run.peak_rss_kib = usage.ru_maxrss;  // Linux: KiB
  run.status = killed ? kCliTimedOut : WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = Slurp(started.work / "stdout.txt");
  run.err = Slurp(started.work / "stderr.txt");
  return run;
}

MeasuredRun RunGlidepathMeasured(const std::string& args, const fs::path& work, double timeout_s) {
  return WaitGlidepath(StartGlidepath(args, work), timeout_s);
}

BackgroundGlidepath::BackgroundGlidepath(const std::string& args, const fs::path& work)
    : out_(work / "stdout.txt"), err_(work / "stderr.txt") {
  fs::create_directories(work);
  const std::string command = std::string("exec ") + GLIDEPATH_CLI + " " + args + " >" + out_.string() + " 2>" + err_.string();
  pid_ = fork();
  if (pid_ == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
}

BackgroundGlidepath::~BackgroundGlidepath() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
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
  if (pid_ > 0) kill(pid_, signal);
}

CliRun BackgroundGlidepath::Wait() {
  CliRun run;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kCliTimeoutSeconds);
  int raw = 0;
  while (pid_ > 0) {
    const int done = waitpid(pid_, &raw, WNOHANG);
    if (done == pid_) {
      run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
      pid_ = -1;
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
      run.status = kCliTimedOut;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  run.out = Slurp(out_);
  run.err = Slurp(err_);
  return run;
}

}  // namespace glidepath::cli_testing
