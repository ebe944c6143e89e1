// ReadInputFile: regular files only, bounded, byte for byte; NULs named in text.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "glidepath/common/input_error.h"
#include "glidepath/common/input_file.h"
#include "glidepath/host/scenario/json_input.h"

namespace glidepath {
namespace {

namespace fs = std::filesystem;

fs::path Dir() {
  const fs::path dir = fs::path(GLIDEPATH_BINARY_DIR) / "test_input_file";
  fs::create_directories(dir);
  return dir;
}

std::string ErrorOf(const std::string& path, InputFileRules rules = {}) {
  try {
    ReadInputFile(path, rules);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFile, ReadsEveryByteOfARegularFile) {
  const fs::path file = Dir() / "bytes.bin";
  const std::string bytes("a\0b\xff\n", 5);
  std::ofstream(file, std::ios::binary) << bytes;
  EXPECT_EQ(ReadInputFile(file.string()), bytes);
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  EXPECT_EQ(ErrorOf("/dev/zero"), "/dev/zero: is a character device, not a regular file");
  EXPECT_EQ(ErrorOf(Dir().string()), Dir().string() + ": is a directory, not a regular file");
  const fs::path fifo = Dir() / "fifo";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(ErrorOf(fifo.string()), fifo.string() + ": is a FIFO (named pipe), not a regular file");  // no writer: no wait
  EXPECT_EQ(ErrorOf((Dir() / "missing").string()), (Dir() / "missing").string() + ": cannot open: No such file or directory");
}

TEST(InputFile, RefusesFilesPastTheLimit) {
  const fs::path file = Dir() / "eleven.txt";
  std::ofstream(file) << "01234567890";
  InputFileRules rules;
  rules.max_bytes = 10;
  EXPECT_EQ(ErrorOf(file.string(), rules),
            file.string() + ": is 11 bytes, larger than the limit of 10 bytes");
  rules.max_bytes = 11;
  EXPECT_EQ(ReadInputFile(file.string(), rules), "01234567890");
}

TEST(InputFile, RefusesAnOversizedFileByItsSizeBeforeReadingIt) {
  // A sparse 64 GiB file: its size is named, which only fstat knows (a bounded read stops after
  // the limit and could not say it), and nothing of it is read.
  const fs::path file = Dir() / "sparse_64GiB.json";
  { std::ofstream(file) << "{}"; }
  fs::resize_file(file, std::uintmax_t{64} << 30);
  EXPECT_EQ(ErrorOf(file.string()),
            file.string() + ": is 68719476736 bytes, larger than the limit of 67108864 bytes");
  fs::remove(file);
}

TEST(InputFile, NulBytesInJsonAreNamed) {
  try {
    ParseJsonText(std::string("{\"a\": 1}\n\0garbage", 17), "f.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.json: a NUL byte at line 2, column 1 (byte 9): a text file has none");
  }
}

TEST(InputFile, LongArraysAreRefusedWhileParsing) {
  std::string text = "{\"points\": [0";
  for (std::size_t i = 0; i < kMaxJsonArrayElements; ++i) text += ",0";
  text += "]}";
  try {
    ParseJsonText(text, "f.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/points");
    EXPECT_NE(e.message().find("more than 24577 elements"), std::string::npos) << e.what();
  }
  // 200 lists of 21000 numbers, each short enough: 4 200 201 values in all.
  std::string list = "[0";
  for (int i = 1; i < 21000; ++i) list += ",0";
  list += "]";
  text = "[" + list;
  for (int i = 1; i < 200; ++i) text += "," + list;
  text += "]";
  try {
    ParseJsonText(text, "f.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("more than 4194304 JSON values"), std::string::npos) << e.what();
  }
}

TEST(InputFile, EscapesControlCharacters) {
  EXPECT_EQ(EscapeControlCharacters(std::string("a\nb\tc\0d\x1b\x7f", 9)), "a\\nb\\tc\\x00d\\x1b\\x7f");
}

}  // namespace
}  // namespace glidepath
