// output/: files appear only on commit; a failure leaves no partial file and no new directory.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace glidepath::host
