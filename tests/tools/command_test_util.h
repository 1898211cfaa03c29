// Shared by the command-line tests: one scratch directory per test case (ctest runs the cases as
// parallel processes) and running the `rlnav` binary in it with its exit code and output.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/io/file_io.h"

namespace rlnav::testing_util {

struct CommandResult {
  int code = -1;
  std::string out;
  std::string err;
};

/// A fresh directory named after the running test case.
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

/// Runs `rlnav ARGS` with `dir` as the working directory.
inline CommandResult RunRlnav(const std::filesystem::path& dir, const std::string& args) {
  const std::filesystem::path out = dir / "stdout.txt";
  const std::filesystem::path err = dir / "stderr.txt";
  std::string command = "cd '";
  command += dir.string();
  command += "' && '";
  command += RLNAV_BINARY;
  command += "' ";
  command += args;
  command += " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(command.c_str());
  CommandResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadTextFile(out);
  r.err = ReadTextFile(err);
  return r;
}

}  // namespace rlnav::testing_util
