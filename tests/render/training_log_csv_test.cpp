#include <cmath>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "pixels.h"
#include "rlnav/render/training_log.h"

namespace rlnav::render {
namespace {

std::filesystem::path WriteCsv(const std::string& name, const std::string& text) {
  const auto path = testing::FreshDir("csv_" + name) / "log.csv";
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::filesystem::path& p) {
  try {
    ReadTrainingLogCsv(p, 0.0);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TrainingLogCsv, ReadsNamedColumnsAndEmptyCellsAsNaN) {
  const auto p = WriteCsv("ok",
                          "episode,steps,reward,running_average,eval_score,q0,extra\n"
                          "1,300,-12.5,-12.5,,3.25,x\n"
                          "2,120,40,13.75,55.5,4,y\r\n");
  const TrainingLog log = ReadTrainingLogCsv(p, 505.0, "SAC");
  ASSERT_EQ(log.episodes.size(), 2u);
  EXPECT_EQ(log.title, "SAC");
  EXPECT_DOUBLE_EQ(log.threshold, 505.0);
  EXPECT_DOUBLE_EQ(log.episodes[0].reward, -12.5);
  EXPECT_TRUE(std::isnan(log.episodes[0].eval_score));
  EXPECT_DOUBLE_EQ(log.episodes[0].q0, 3.25);
  EXPECT_EQ(log.episodes[1].episode, 2);
  EXPECT_EQ(log.episodes[1].steps, 120);
  EXPECT_TRUE(std::isnan(log.episodes[1].critic_loss));  // not in the file
  EXPECT_DOUBLE_EQ(log.episodes[1].eval_score, 55.5);
}

TEST(TrainingLogCsv, ErrorsNameThePathLineAndColumn) {
  const auto missing = WriteCsv("missing", "episode,reward,eval_score,q0\n1,2,3,4\n");
  EXPECT_NE(ErrorOf(missing).find("log.csv:1: missing column 'running_average' (header: "
                                  "'episode,reward,eval_score,q0')"),
            std::string::npos)
      << ErrorOf(missing);
  const auto bad = WriteCsv("bad",
                            "episode,reward,running_average,eval_score,q0\n1,2,3,4,5\n"
                            "2,abc,3,4,5\n");
  const std::string e = ErrorOf(bad);
  EXPECT_NE(e.find("log.csv:3: reward: expected a number, got 'abc'"), std::string::npos) << e;
  const auto empty_reward =
      WriteCsv("nan", "episode,reward,running_average,eval_score,q0\n1,,3,4,5\n");
  EXPECT_NE(ErrorOf(empty_reward).find("log.csv:2: reward: expected a finite number, got ''"),
            std::string::npos)
      << ErrorOf(empty_reward);
  const auto no_rows = WriteCsv("norows", "episode,reward,running_average,eval_score,q0\n");
  EXPECT_NE(ErrorOf(no_rows).find("no rows"), std::string::npos);
  EXPECT_NE(ErrorOf("/nonexistent_rlnav/log.csv").find("cannot read file"), std::string::npos);
}

}  // namespace
}  // namespace rlnav::render
