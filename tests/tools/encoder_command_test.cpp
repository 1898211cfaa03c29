// `rlnav encoder dataset|train|eval` end to end: the binary is run on small files, its outputs are
// checked against the library, and bad input must exit with 2 and a located message.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command.h"
#include "rlnav/encoder/training.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

class EncoderCommandTest : public test::CommandTest {
 protected:
  // Runs `rlnav encoder <args>` in the test directory.
  test::CommandResult Encoder(const std::string& args) { return Run("encoder " + args); }

  static std::string LastLine(const std::string& text) {
    std::istringstream in(text);
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty()) last = line;
    }
    return last;
  }
};

TEST_F(EncoderCommandTest, DatasetTrainEvalEndToEnd) {
  test::CommandResult r = Encoder("dataset --samples 800 --seed 3 --out data.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  const CollisionDataset data = LoadCollisionDatasetCsv(dir_ / "data.csv");
  ASSERT_EQ(data.size(), 800);
  // The file is the library's dataset for that seed.
  CollisionDatasetConfig config;
  config.num_samples = 800;
  const CollisionDataset expected = GenerateCollisionDataset(config, 3);
  EXPECT_TRUE(data.inputs == expected.inputs);
  EXPECT_EQ(data.labels, expected.labels);
  EXPECT_NE(r.out.find("positives " + std::to_string(expected.num_positive())), std::string::npos)
      << r.out;

  r = Encoder("train --data data.csv --out model.rlnn --epochs 2 --seed 4 --log log.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("epoch 2/2"), std::string::npos) << r.out;
  // Not a terminal: plain progress lines with the rate and ETA.
  EXPECT_NE(r.err.find("epoch/s, ETA"), std::string::npos) << r.err;
  CsvReader log = CsvReader::Load(dir_ / "log.csv");
  const int epoch = log.RequireColumn("epoch");
  const int val_acc = log.RequireColumn("validation_accuracy");
  log.RequireColumn("train_loss");
  int rows = 0;
  while (log.Next()) {
    EXPECT_EQ(log.Integer(epoch), ++rows);
    EXPECT_GT(log.FiniteDouble(val_acc), 0.5);
  }
  EXPECT_EQ(rows, 2);
  // The same command gives the same model bytes.
  const std::string first = ReadTextFile(dir_ / "model.rlnn");
  ASSERT_EQ(Encoder("train --data data.csv --out again.rlnn --epochs 2 --seed 4").code, 0);
  EXPECT_EQ(ReadTextFile(dir_ / "again.rlnn"), first);

  r = Encoder("eval --model model.rlnn --data data.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  const BinaryMetrics m = EvaluateClassifier(EncoderClassifier::Load(dir_ / "model.rlnn"), data);
  char expected_last[64];
  std::snprintf(expected_last, sizeof expected_last, "accuracy %.5f", m.accuracy());
  EXPECT_EQ(LastLine(r.out), expected_last);
  EXPECT_NE(r.out.find("recall "), std::string::npos);
  EXPECT_NE(r.out.find("balanced_accuracy "), std::string::npos);
  EXPECT_NE(r.out.find("precision "), std::string::npos);
  EXPECT_NE(r.out.find("actual_1"), std::string::npos);
}

TEST_F(EncoderCommandTest, BadInputExitsWithTwoAndALocatedMessage) {
  std::string header;
  for (const std::string& c : CollisionDatasetColumns(10)) {
    if (!header.empty()) header += ',';
    header += c;
  }
  std::string row = "0";
  for (int k = 1; k < 30; ++k)
    row += ",1";
  Write("bad.csv", header + "\n" + row + ",0\n" + row + ",7\n");
  test::CommandResult r = Encoder("train --data bad.csv --out m.rlnn");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv:3: label: expected 0 or 1, got 7"), std::string::npos) << r.err;
  r = Encoder("eval --model m.rlnn --data bad.csv");
  EXPECT_EQ(r.code, 2);

  Write("good.csv", header + "\n" + row + ",0\n" + row + ",1\n");
  Write("notamodel.rlnn", "hello");
  r = Encoder("eval --model notamodel.rlnn --data good.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("notamodel.rlnn"), std::string::npos) << r.err;

  EXPECT_EQ(Encoder("train --data missing.csv --out m.rlnn").code, 2);
  EXPECT_EQ(Encoder("train --data good.csv --out nodir/m.rlnn").code, 2);
  EXPECT_EQ(Encoder("train --data good.csv --out m.rlnn --recipe fast").code, 2);
  EXPECT_EQ(Encoder("dataset --samples 0 --out d.csv").code, 2);
  EXPECT_EQ(Encoder("dataset --samples 10").code, 2);  // --out is required
  EXPECT_EQ(Encoder("dataset --samples 10 --out nodir/d.csv").code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "m.rlnn"));
}

// `rlnav encoder dataset --config` draws the file's dataset; --samples and --seed override it.
TEST(EncoderDatasetCommandTest, ConfigFileSetsTheDataset) {
  const fs::path dir = test::CaseDirectory("rlnav_dataset_");
  WriteFileAtomically(dir / "d.yaml", "dataset: {num_samples: 30, max_obstacles: 3}\nseed: 11\n");
  test::CommandResult run = test::RunRlnav(dir, "encoder dataset --config d.yaml --out a.csv");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("samples 30, seed 11"), std::string::npos) << run.out;
  run = test::RunRlnav(dir,
                       "encoder dataset --config encoder_dataset --samples 20 "
                       "--seed 4 --out b.csv");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("samples 20, seed 4"), std::string::npos) << run.out;
  // The built-in file is the thesis recipe: the same rows as --recipe thesis.
  ASSERT_EQ(test::RunRlnav(dir, "encoder dataset --samples 20 --seed 4 --out c.csv").code, 0);
  EXPECT_EQ(ReadTextFile(dir / "b.csv"), ReadTextFile(dir / "c.csv"));
  WriteFileAtomically(dir / "bad.yaml", "dataset: {max_obstacles: 12}\n");
  run = test::RunRlnav(dir, "encoder dataset --config bad.yaml --out x.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("bad.yaml:1:26: dataset.max_obstacles: expected <= sensor.max_rows"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(test::RunRlnav(dir,
                           "encoder dataset --config d.yaml --recipe large --out "
                           "x.csv")
                .code,
            2);
  fs::remove_all(dir);
}

// Issue 29 class 3: the dataset, the model and the log are three files; the dataset file may not
// be replaced by what it trains, nor a --config file by the dataset it draws.
TEST_F(EncoderCommandTest, AnOutputThatIsAnInputOrAnotherOutputIsRefused) {
  ASSERT_EQ(Encoder("dataset --samples 50 --seed 3 --out d.csv").code, 0);
  const std::string data = ReadTextFile(dir_ / "d.csv");
  const auto refused = [&](const std::string& args, const std::string& message) {
    const test::CommandResult r = Encoder(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  };
  refused("train --data d.csv --out d.csv",
          "--out: 'd.csv' is also --data; an output may not replace an input");
  refused("train --data d.csv --out m.rlnn --log ./d.csv",
          "--log: './d.csv' is also --data; an output may not replace an input");
  refused("train --data d.csv --out m.rlnn --log m.rlnn",
          "--log: 'm.rlnn' is also --out; two outputs of one command may not be one file");
  EXPECT_EQ(ReadTextFile(dir_ / "d.csv"), data);
  EXPECT_FALSE(fs::exists(dir_ / "m.rlnn"));
  const std::string config = "dataset: {num_samples: 30}\nseed: 2\n";
  Write("c.yaml", config);
  refused("dataset --config c.yaml --out c.yaml",
          "--out: 'c.yaml' is also --config; an output may not replace an input");
  EXPECT_EQ(ReadTextFile(dir_ / "c.yaml"), config);
}

}  // namespace
}  // namespace rlnav
