// `rlnav encoder dataset|train|eval` end to end: the binary is run on small files, its outputs are
// checked against the library, and bad input must exit with 2 and a located message.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/encoder/training.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

class EncoderCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = "rlnav_encoder_cmd_";  // appended: GCC 12 -Wrestrict false positive
    name += ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::path(::testing::TempDir()) / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  // Runs `rlnav encoder <args>` in the test directory.
  RunResult Encoder(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    std::string cmd = "cd '";
    cmd += dir_.string();
    cmd += "' && '";
    cmd += RLNAV_BINARY;
    cmd += "' encoder " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    RunResult run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = ReadTextFile(out);
    run.err = ReadTextFile(err);
    return run;
  }

  static std::string LastLine(const std::string& text) {
    std::istringstream in(text);
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty()) last = line;
    }
    return last;
  }

  fs::path dir_;
};

TEST_F(EncoderCommandTest, DatasetTrainEvalEndToEnd) {
  RunResult r = Encoder("dataset --samples 800 --seed 3 --out data.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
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
  ASSERT_EQ(r.exit_code, 0) << r.err;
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
  ASSERT_EQ(Encoder("train --data data.csv --out again.rlnn --epochs 2 --seed 4").exit_code, 0);
  EXPECT_EQ(ReadTextFile(dir_ / "again.rlnn"), first);

  r = Encoder("eval --model model.rlnn --data data.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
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
  RunResult r = Encoder("train --data bad.csv --out m.rlnn");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.csv:3: label: expected 0 or 1, got 7"), std::string::npos) << r.err;
  r = Encoder("eval --model m.rlnn --data bad.csv");
  EXPECT_EQ(r.exit_code, 2);

  Write("good.csv", header + "\n" + row + ",0\n" + row + ",1\n");
  Write("notamodel.rlnn", "hello");
  r = Encoder("eval --model notamodel.rlnn --data good.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("notamodel.rlnn"), std::string::npos) << r.err;

  EXPECT_EQ(Encoder("train --data missing.csv --out m.rlnn").exit_code, 2);
  EXPECT_EQ(Encoder("train --data good.csv --out nodir/m.rlnn").exit_code, 2);
  EXPECT_EQ(Encoder("train --data good.csv --out m.rlnn --recipe fast").exit_code, 2);
  EXPECT_EQ(Encoder("dataset --samples 0 --out d.csv").exit_code, 2);
  EXPECT_EQ(Encoder("dataset --samples 10").exit_code, 2);  // --out is required
  EXPECT_EQ(Encoder("dataset --samples 10 --out nodir/d.csv").exit_code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "m.rlnn"));
}

}  // namespace
}  // namespace rlnav
