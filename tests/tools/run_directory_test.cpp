#include "run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "commands.h"
#include "rlnav/io/file_io.h"
#include "scratch_dir.h"

namespace rlnav::tools {
namespace {

namespace fs = std::filesystem;

class RunDirectoryTest : public test::ScratchDirTest {
 protected:
  // The message of the UsageError opening `dir` throws ("" if it opens).
  static std::string ErrorOf(const fs::path& dir, RunDirectory::Existing existing) {
    try {
      RunDirectory run(dir, "--out", existing, {"metrics.json"});
    } catch (const UsageError& e) {
      return e.what();
    }
    return "";
  }
};

// What every command checks before its work (issue 29 class 3): an output that is one of its
// inputs is bad input (UsageError, exit 2) naming both options.
TEST_F(RunDirectoryTest, AnOutputThatIsAnInputIsAUsageErrorNamingBothOptions) {
  const fs::path seeds = Write("seeds.csv", "x,y,theta\n");
  try {
    CheckDistinctFiles({{"--seeds", seeds}}, {{"--out's metrics.json", dir_ / "metrics.json"},
                                              {"--out's episodes.csv", seeds}});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "--out's episodes.csv: '" + seeds.string() +
                                         "' is also --seeds; an output may not replace an input");
  }
  EXPECT_NO_THROW(
      CheckDistinctFiles({{"--seeds", seeds}}, {{"--out's metrics.json", dir_ / "metrics.json"}}));
  EXPECT_EQ(ReadTextFile(seeds), "x,y,theta\n");
}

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

TEST_F(RunDirectoryTest, APrefixPatternReplacesEveryMatchingName) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out);
  WriteFileAtomically(out / "best_1.policy", "a");
  WriteFileAtomically(out / "best_2.policy", "b");
  WriteFileAtomically(out / "other", "c");
  { RunDirectory run(out, "--out", RunDirectory::Existing::kReplace, {"best_*"}); }
  EXPECT_FALSE(fs::exists(out / "best_1.policy"));
  EXPECT_FALSE(fs::exists(out / "best_2.policy"));
  EXPECT_TRUE(fs::exists(out / "other"));
}

TEST_F(RunDirectoryTest, ADirectoryInUseOrAFileIsAUsageError) {
  const fs::path out = dir_ / "run";
  RunDirectory first(out, "--out", RunDirectory::Existing::kRefuse, {});
  EXPECT_EQ(ErrorOf(out, RunDirectory::Existing::kReuse),
            "--out: '" + out.string() + "' is in use: another rlnav command is writing into it");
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
}  // namespace rlnav::tools
