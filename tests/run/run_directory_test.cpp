#include "rlnav/run/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/io/file_io.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

class RunDirectoryTest : public test::ScratchDirTest {
 protected:
  // The message of the error opening `dir` throws ("" if it opens).
  static std::string ErrorOf(const fs::path& dir, RunDirectory::Existing existing) {
    try {
      RunDirectory run(dir, "--out", existing, {"metrics.json"});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(RunDirectoryTest, CreatesTheDirectoryAndRemovesItAgainIfNothingWasWritten) {
  const fs::path out = dir_ / "a" / "b";
  {
    RunDirectory run(out, "--out", RunDirectory::Existing::kRefuse, {}, {"episodes"});
    EXPECT_TRUE(fs::is_directory(out / "episodes"));
    EXPECT_EQ(run.path(), out);
  }
  EXPECT_FALSE(fs::exists(dir_ / "a"));  // both levels it made, and the empty subdirectory
  {
    RunDirectory run(out, "--out", RunDirectory::Existing::kRefuse, {}, {"episodes"});
    run.Keep();
  }
  EXPECT_TRUE(fs::is_directory(out / "episodes"));
  {
    RunDirectory run(dir_ / "c", "--out", RunDirectory::Existing::kRefuse, {});
    WriteFileAtomically(dir_ / "c" / "metrics.json", "{}");
  }
  EXPECT_TRUE(fs::exists(dir_ / "c" / "metrics.json"));  // what was written stays
}

// The Python doors name their own way to replace a run.
TEST_F(RunDirectoryTest, TheRefusalNamesWhatReplacesTheRun) {
  fs::create_directories(dir_ / "run");
  WriteFileAtomically(dir_ / "run" / "summary.json", "{}");
  try {
    RunDirectory run(dir_ / "run", "out", RunDirectory::Existing::kRefuse, {"summary.json"}, {},
                     "pass force=True to replace the run in it");
    FAIL() << "no error";
  } catch (const ExistingRunError& e) {
    EXPECT_EQ(std::string(e.what()), "out: '" + (dir_ / "run").string() +
                                         "' already holds files; choose another directory or "
                                         "pass force=True to replace the run in it");
  }
}

TEST_F(RunDirectoryTest, AnEarlierRunIsRefusedReplacedOrReused) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out / "empty");
  EXPECT_EQ(ErrorOf(out, RunDirectory::Existing::kRefuse), "");  // only empty directories
  WriteFileAtomically(out / "metrics.json", "old");
  WriteFileAtomically(out / "notes.txt", "mine");
  EXPECT_EQ(ErrorOf(out, RunDirectory::Existing::kRefuse),
            "--out: '" + out.string() +
                "' already holds files; choose another directory or pass --force to replace the "
                "run in it");
  EXPECT_EQ(ErrorOf(out, RunDirectory::Existing::kReuse), "");
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
  EXPECT_EQ(ErrorOf(out, RunDirectory::Existing::kReplace), "");
  EXPECT_FALSE(fs::exists(out / "metrics.json"));  // the command's output
  EXPECT_TRUE(fs::exists(out / "notes.txt"));      // anything else is left alone
}

TEST_F(RunDirectoryTest, APrefixOrSuffixPatternReplacesEveryMatchingName) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out);
  WriteFileAtomically(out / "best_1.policy", "a");
  WriteFileAtomically(out / "best_2.policy", "b");
  WriteFileAtomically(out / "other", "c");
  WriteFileAtomically(out / "leader_train_sac.policy", "d");
  WriteFileAtomically(out / "notes.txt", "e");
  { RunDirectory run(out, "--out", RunDirectory::Existing::kReplace, {"best_*"}); }
  EXPECT_FALSE(fs::exists(out / "best_1.policy"));
  EXPECT_FALSE(fs::exists(out / "best_2.policy"));
  EXPECT_TRUE(fs::exists(out / "other"));
  // A suffix pattern (`rlnav train --force`'s "*.policy": the final policy, named after the run).
  { RunDirectory run(out, "--out", RunDirectory::Existing::kReplace, {"*.policy"}); }
  EXPECT_FALSE(fs::exists(out / "leader_train_sac.policy"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
}

TEST_F(RunDirectoryTest, ADirectoryInUseOrAFileIsBadInput) {
  const fs::path out = dir_ / "run";
  RunDirectory first(out, "--out", RunDirectory::Existing::kRefuse, {});
  EXPECT_EQ(ErrorOf(out, RunDirectory::Existing::kReuse),
            "--out: '" + out.string() + "' is in use: another rlnav process is writing into it");
  WriteFileAtomically(dir_ / "file", "x");
  EXPECT_EQ(ErrorOf(dir_ / "file", RunDirectory::Existing::kRefuse),
            "--out: '" + (dir_ / "file").string() + "' exists and is not a directory");
  EXPECT_EQ(ErrorOf("", RunDirectory::Existing::kRefuse),
            "--out: expected a directory, got an empty path");
}

TEST_F(RunDirectoryTest, TemporariesOfKilledWritersAreRemovedOnOpen) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out / "episodes");
  // A dead writer's temporaries (pid 2^22 + 1 is above Linux's pid limit) here and one down.
  const std::string dead = ".metrics.json.4194305.0.tmp";
  WriteFileAtomically(out / dead, "partial");
  WriteFileAtomically(out / "episodes" / dead, "partial");
  // This process's own temporary is left alone.
  const fs::path mine = TemporarySibling(out / "x");
  WriteFileAtomically(mine, "in progress");
  { RunDirectory run(out, "--out", RunDirectory::Existing::kReuse, {}); }
  EXPECT_FALSE(fs::exists(out / dead));
  EXPECT_FALSE(fs::exists(out / "episodes" / dead));
  EXPECT_TRUE(fs::exists(mine));
}

}  // namespace
}  // namespace rlnav
