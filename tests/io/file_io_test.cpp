#include "rlnav/io/file_io.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include "rlnav/io/input_error.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("rlnav_file_io_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int EntriesInDir() const {
    int n = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_))
      ++n;
    return n;
  }

  fs::path dir_;
};

TEST_F(FileIoTest, WritesThenReadsBackTheSameBytes) {
  const std::string bytes("line 1\nline 2\r\n\0binary\xff", 22);
  WriteFileAtomically(dir_ / "out.txt", bytes);
  EXPECT_EQ(ReadTextFile(dir_ / "out.txt"), bytes);
  EXPECT_EQ(EntriesInDir(), 1) << "a temporary file was left behind";
}

TEST_F(FileIoTest, ReplacesAnExistingFileWhole) {
  { std::ofstream(dir_ / "out.txt") << "an old and much longer content than the new one\n"; }
  WriteFileAtomically(dir_ / "out.txt", "new\n");
  EXPECT_EQ(ReadTextFile(dir_ / "out.txt"), "new\n");
  EXPECT_EQ(EntriesInDir(), 1);
}

TEST_F(FileIoTest, WritesAnEmptyFile) {
  WriteFileAtomically(dir_ / "empty.txt", "");
  EXPECT_TRUE(fs::exists(dir_ / "empty.txt"));
  EXPECT_EQ(fs::file_size(dir_ / "empty.txt"), 0u);
}

TEST_F(FileIoTest, MissingDirectoryThrowsAndLeavesNothing) {
  try {
    WriteFileAtomically(dir_ / "no_such_dir" / "out.txt", "x");
    FAIL() << "no error";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir"), std::string::npos) << e.what();
    EXPECT_EQ(e.code(), std::errc::no_such_file_or_directory);
  }
  EXPECT_EQ(EntriesInDir(), 0);
}

TEST_F(FileIoTest, RenameOntoADirectoryFailsAndRemovesTheTemporary) {
  fs::create_directories(dir_ / "target" / "child");
  EXPECT_THROW(WriteFileAtomically(dir_ / "target", "x"), std::system_error);
  EXPECT_EQ(EntriesInDir(), 1);  // only the directory itself
  EXPECT_TRUE(fs::is_directory(dir_ / "target"));
}

TEST_F(FileIoTest, ReadingAMissingFileIsAnInputError) {
  const fs::path missing = dir_ / "missing.yaml";
  try {
    ReadTextFile(missing);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing.string() + ": cannot read file: No such file or directory");
    EXPECT_EQ(e.location().file, missing.string());
  }
}

TEST_F(FileIoTest, ReadingADirectoryIsAnInputError) {
  try {
    ReadTextFile(dir_);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir_.string() + ": cannot read file: is a directory");
  }
}

}  // namespace
}  // namespace rlnav
