// output/: files appear only on commit; a failure leaves no partial file and no new directory;
// a busy directory is refused, a dead run's temporaries removed, a write error named.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "glidepath/host/output/output_dir.h"
#include "glidepath/common/input_error.h"

namespace glidepath::host {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(GLIDEPATH_BINARY_DIR) / "test_output" / name;
  fs::remove_all(dir);
  return dir;
}

TEST(OutputDir, CommitRenamesIntoPlace) {
  const fs::path dir = FreshDir("commit");
  {
    OutputDir out(dir.string());
    out.WriteFile("a.txt", "alpha");
    out.Open("b.txt") << "beta";
    EXPECT_FALSE(fs::exists(dir / "a.txt"));
    out.Commit();
  }
  std::ifstream a(dir / "a.txt"), b(dir / "b.txt");
  std::string text;
  a >> text;
  EXPECT_EQ(text, "alpha");
  b >> text;
  EXPECT_EQ(text, "beta");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
}

TEST(OutputDir, FailureLeavesNothing) {
  const fs::path dir = FreshDir("failure");
  try {
    OutputDir out(dir.string());
    out.WriteFile("a.txt", "alpha");
    throw std::runtime_error("late failure");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(dir));  // we created it, so we removed it

  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "user file";
  try {
    OutputDir out(dir.string());
    out.WriteFile("a.txt", "alpha");
    throw std::runtime_error("late failure");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(fs::exists(dir / "keep.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(OutputDir, RefusesAFileAsDirectory) {
  const fs::path dir = FreshDir("file");
  fs::create_directories(dir.parent_path());
  std::ofstream(dir) << "not a directory";
  EXPECT_THROW(OutputDir(dir.string()), InputError);
  fs::remove(dir);
}

std::size_t Entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(OutputDir, RefusesABusyDirectory) {
  const fs::path dir = FreshDir("busy");
  {
    OutputDir first(dir.string());
    first.WriteFile("a.txt", "alpha");
    try {
      OutputDir second(dir.string());
      ADD_FAILURE() << "a second OutputDir on a locked directory";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another glidepath run"), std::string::npos) << e.what();
    }
    first.Commit();
  }
  {
    OutputDir again(dir.string());  // free once the first is gone
    again.Commit();
  }
  EXPECT_FALSE(fs::exists(dir / OutputDir::kLockName));
}

TEST(OutputDir, TemporaryNamesAreUnique) {
  const fs::path dir = FreshDir("unique");
  OutputDir out(dir.string());
  out.Open("a.txt") << "one";
  out.Open("b.txt") << "two";
  std::size_t temporaries = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name == OutputDir::kLockName) continue;
    // ".a.txt.partial.XXXXXX": mkstemp's six characters make it unique.
    EXPECT_TRUE(name.rfind(".a.txt.partial.", 0) == 0 || name.rfind(".b.txt.partial.", 0) == 0) << name;
    EXPECT_EQ(name.size(), std::string(".a.txt.partial.XXXXXX").size()) << name;
    ++temporaries;
  }
  EXPECT_EQ(temporaries, 2u);
}

TEST(OutputDir, RemovesStaleTemporariesOfADeadRun) {
  const fs::path dir = FreshDir("stale");
  fs::create_directories(dir);
  for (const char* name : {".trace.csv.partial.Ab12Cd", ".plan.bin.backup.Zz9911", ".plot.svg.partial"}) std::ofstream(dir / name) << "stale";
  std::ofstream(dir / ".user") << "kept";
  std::ofstream(dir / "notes.partial") << "kept";
  OutputDir out(dir.string());
  EXPECT_EQ(Entries(dir), 3u);  // .user, notes.partial and the lock
  EXPECT_TRUE(fs::exists(dir / ".user"));
}

TEST(OutputDir, ChecksEveryTargetBeforeRenamingAny) {
  const fs::path dir = FreshDir("targets");
  fs::create_directories(dir / "report.json");
  std::ofstream(dir / "plan.bin") << "old plan";
  try {
    OutputDir out(dir.string());
    out.WriteFile("plan.bin", "new plan");
    out.WriteFile("plan.h", "new header");
    out.WriteFile("report.json", "{}");
    out.Commit();
    ADD_FAILURE() << "committed over a directory";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "report.json").string());
  }
  std::ifstream plan(dir / "plan.bin");
  std::string text;
  std::getline(plan, text);
  EXPECT_EQ(text, "old plan");
  EXPECT_EQ(Entries(dir), 2u);  // plan.bin and report.json/: no plan.h, no temporaries, no lock
}

TEST(OutputDir, ReplacesExistingFilesAndLeavesNoBackups) {
  const fs::path dir = FreshDir("replace");
  fs::create_directories(dir);
  std::ofstream(dir / "a.txt") << "old";
  {
    OutputDir out(dir.string());
    out.WriteFile("a.txt", "new");
    out.Commit();
  }
  std::ifstream a(dir / "a.txt");
  std::string text;
  a >> text;
  EXPECT_EQ(text, "new");
  EXPECT_EQ(Entries(dir), 1u);
}

// A rename that fails after another went through: "sub/x.txt" has its temporary in DIR/.sub
// (made here) but no DIR/sub to be renamed into, so its rename fails after a.txt's, and a.txt
// must be put back as it was.
TEST(OutputDir, RollsBackWhenARenameFailsPartWay) {
  const fs::path dir = FreshDir("rollback");
  fs::create_directories(dir / ".sub");
  std::ofstream(dir / "a.txt") << "old";
  try {
    OutputDir out(dir.string());
    out.WriteFile("a.txt", "new");
    out.WriteFile("b.txt", "new");
    out.WriteFile("sub/x.txt", "new");
    out.Commit();
    ADD_FAILURE() << "committed into a missing directory";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "sub/x.txt").string());
    EXPECT_NE(e.message().find("cannot rename into place: No such file or directory"), std::string::npos) << e.what();
  }
  std::ifstream a(dir / "a.txt");
  std::string text;
  a >> text;
  EXPECT_EQ(text, "old");
  EXPECT_FALSE(fs::exists(dir / "b.txt"));
  EXPECT_EQ(Entries(dir), 2u);  // a.txt and .sub/
  EXPECT_TRUE(fs::is_empty(dir / ".sub"));
}

// RLIMIT_FSIZE stands in for a full disk: the file that failed is named, with strerror.
TEST(OutputDir, AWriteErrorNamesTheFileAndTheReason) {
  const fs::path dir = FreshDir("full");
  struct rlimit saved {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = saved;
  small.rlim_cur = 1 << 20;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message, file;
  try {
    OutputDir out(dir.string());
    std::ostream& big = out.Open("big.csv");
    const std::string chunk(1 << 16, 'x');
    for (int i = 0; i < 40; ++i) big << chunk;
    out.WriteFile("small.txt", "fits");
    out.Commit();
  } catch (const InputError& e) {
    message = e.message();
    file = e.file();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_EQ(file, (dir / "big.csv").string());
  EXPECT_EQ(message, "cannot write: File too large");
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace glidepath::host
