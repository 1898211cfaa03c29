// Running the `rlnav` binary (RLNAV_BINARY, set by the test's CMake target) end to end, with its
// exit code and output, for the command-line tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/io/file_io.h"
#include "scratch_dir.h"

namespace rlnav::test {

struct CommandResult {
  int code = -1;    ///< exit code; -1 if the process did not exit normally
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// Runs `rlnav ARGS` (ARGS as a shell would split them) with `dir` as the working directory; the
/// output goes through dir/stdout.txt and dir/stderr.txt.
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

/// "base: <source>/scenarios/<file>\n": the first line of a test scenario derived from a shipped
/// one (docs/scenarios.md, `base`).
inline std::string BaseScenario(const std::string& file) {
  std::string line = "base: ";
  line += RLNAV_SOURCE_DIR;
  line += "/scenarios/";
  line += file;
  line += '\n';
  return line;
}

/// A command-line test: a scratch directory (ScratchDirTest) to run `rlnav` in.
class CommandTest : public ScratchDirTest {
 protected:
  /// RunRlnav(dir_, args).
  CommandResult Run(const std::string& args) const { return RunRlnav(dir_, args); }
  /// Run(args), expecting the exit code `code` (a failure shows the command and its stderr).
  CommandResult RunExpecting(int code, const std::string& args) const {
    CommandResult r = Run(args);
    EXPECT_EQ(r.code, code) << args << "\n" << r.err;
    return r;
  }
};

}  // namespace rlnav::test
