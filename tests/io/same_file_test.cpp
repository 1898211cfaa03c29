// Whether two paths name one file: links, hard links and "..", files not yet written, and the
// messages of RequireDistinctFiles; each identity is checked against how the paths were made.
#include "rlnav/io/same_file.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "error_of.h"
#include "rlnav/io/input_error.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

class SameFileTest : public test::ScratchDirTest {};

TEST_F(SameFileTest, ALinkAHardLinkAndADotDotPathNameTheFileTheyReach) {
  fs::create_directories(dir_ / "sub");
  const fs::path file = Write("a.csv", "step\n");
  fs::create_symlink("a.csv", dir_ / "link.csv");
  fs::create_symlink("link.csv", dir_ / "chain.csv");
  fs::create_hard_link(file, dir_ / "hard.csv");
  const FileIdentity id = IdentifyFile(file);
  EXPECT_TRUE(id.rest.empty());
  EXPECT_EQ(IdentifyFile(dir_ / "link.csv"), id);
  EXPECT_EQ(IdentifyFile(dir_ / "chain.csv"), id);
  EXPECT_EQ(IdentifyFile(dir_ / "hard.csv"), id);
  EXPECT_EQ(IdentifyFile(dir_ / "sub" / ".." / "a.csv"), id);
  // A copy is another file.
  fs::copy_file(file, dir_ / "copy.csv");
  EXPECT_NE(IdentifyFile(dir_ / "copy.csv"), id);
}

TEST_F(SameFileTest, AFileNotWrittenYetIsItsDirectoryAndName) {
  fs::create_directories(dir_ / "runs");
  fs::create_directory_symlink("runs", dir_ / "latest");
  const FileIdentity id = IdentifyFile(dir_ / "runs" / "m.json");
  EXPECT_EQ(id.rest, "m.json");
  EXPECT_EQ(IdentifyFile(dir_ / "latest" / "m.json"), id);  // through a linked directory
  EXPECT_EQ(IdentifyFile(dir_ / "runs" / "." / "m.json"), id);
  EXPECT_NE(IdentifyFile(dir_ / "runs" / "n.json"), id);
  // Neither the directory nor the file exists: the nearest existing ancestor and the rest.
  const FileIdentity deep = IdentifyFile(dir_ / "new" / "run" / "checkpoint.rlckpt");
  EXPECT_EQ(deep.rest, "new/run/checkpoint.rlckpt");
  EXPECT_EQ(IdentifyFile(dir_ / "new" / "x" / ".." / "run" / "checkpoint.rlckpt"), deep);
  // A dangling link is the file a write through it creates.
  fs::create_symlink("runs/target.csv", dir_ / "dangling.csv");
  EXPECT_EQ(IdentifyFile(dir_ / "dangling.csv"), IdentifyFile(dir_ / "runs" / "target.csv"));
  EXPECT_EQ(IdentifyFile(dir_ / "dangling.csv").rest, "target.csv");
}

TEST_F(SameFileTest, AnOutputThatIsAnInputOrAnotherOutputNamesBothOptions) {
  const fs::path actions = Write("A.csv", "step\n");
  fs::create_symlink("A.csv", dir_ / "L.csv");
  const std::vector<NamedFile> inputs{{"--world", dir_ / "w.yaml"}, {"--actions", actions}};
  const std::string same = test::ErrorOf<InputError>([&] {
    RequireDistinctFiles(inputs, {{"--out", actions}});
  });
  EXPECT_EQ(same, "--out: '" + actions.string() +
                      "' is also --actions; an output may not replace an input");
  const std::string linked = test::ErrorOf<InputError>([&] {
    RequireDistinctFiles(inputs, {{"--out", dir_ / "L.csv"}});
  });
  EXPECT_EQ(linked, "--out: '" + (dir_ / "L.csv").string() + "' is also --actions ('" +
                        actions.string() + "'); an output may not replace an input");
  // Two outputs of one command, neither written yet, in a directory that does not exist yet.
  const std::string outputs = test::ErrorOf<InputError>([&] {
    RequireDistinctFiles({}, {{"--out's checkpoint.rlckpt", dir_ / "clob" / "checkpoint.rlckpt"},
                              {"--model", dir_ / "clob" / "checkpoint.rlckpt"}});
  });
  EXPECT_EQ(outputs, "--model: '" + (dir_ / "clob" / "checkpoint.rlckpt").string() +
                         "' is also --out's checkpoint.rlckpt; two outputs of one command may "
                         "not be one file");
  EXPECT_FALSE(fs::exists(dir_ / "clob"));  // nothing made or written
}

TEST_F(SameFileTest, DistinctFilesARewrittenInputAndUnusedOptionsPass) {
  const fs::path checkpoint = Write("checkpoint.rlckpt", "x");
  // --resume DIR/checkpoint.rlckpt is rewritten in place by design; another output may not be it.
  const std::vector<NamedFile> inputs{{"--resume", checkpoint}, {"--warm-start", {}}};
  EXPECT_NO_THROW(RequireDistinctFiles(
      inputs, {{"--out's checkpoint.rlckpt", checkpoint, "--resume"}, {"--model", {}}}));
  EXPECT_NE(test::ErrorOf<InputError>([&] {
              RequireDistinctFiles(inputs, {{"--model", checkpoint}});
            }).find("--model: '"),
            std::string::npos);
  // The same input twice (two plots of one record) is not a conflict.
  EXPECT_NO_THROW(RequireDistinctFiles({{"records", checkpoint}, {"records", checkpoint}},
                                       {{"--out", dir_ / "t.png"}}));
}

}  // namespace
}  // namespace rlnav
