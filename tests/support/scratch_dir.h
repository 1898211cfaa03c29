// Scratch directories for tests that write files: one per test case (ctest runs the cases as
// parallel processes, and parameterised cases of different suites share names such as
// "Cases/0"), fresh at the start and removed at the end.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace rlnav::test {

/// A fresh, empty directory "<prefix><suite>_<case>" under gtest's TempDir() for the running test
/// case ('/' of parameterised names replaced by '_').
inline std::filesystem::path CaseDirectory(const std::string& prefix) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = prefix;  // appended: GCC 12 -Wrestrict false positive on "x" + s
  name += info->test_suite_name();
  name += "_";
  name += info->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to `path` byte for byte (no atomic rename: test input) and returns the path.
inline std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

/// A fixture whose `dir_` is a fresh CaseDirectory("rlnav_") (named after the suite and the
/// case), removed after the case unless the environment sets RLNAV_KEEP_TEST_OUTPUT (to look at
/// what a test wrote).
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = CaseDirectory("rlnav_"); }
  void TearDown() override {
    if (std::getenv("RLNAV_KEEP_TEST_OUTPUT") == nullptr) std::filesystem::remove_all(dir_);
  }
  /// WriteFile(dir_ / name, text).
  std::filesystem::path Write(const std::string& name, const std::string& text) const {
    return WriteFile(dir_ / name, text);
  }

  std::filesystem::path dir_;
};

}  // namespace rlnav::test
