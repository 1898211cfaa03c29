// The checks every command makes before its work (tools/run_directory.cpp); the run directory
// itself is tested in tests/run/run_directory_test.cpp.
#include "run_directory.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "commands.h"
#include "rlnav/io/file_io.h"
#include "scratch_dir.h"

namespace rlnav::tools {
namespace {

namespace fs = std::filesystem;

using RunDirectoryTest = test::ScratchDirTest;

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

}  // namespace
}  // namespace rlnav::tools
