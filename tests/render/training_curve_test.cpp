#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "pixels.h"
#include "rlnav/render/plots.h"

namespace rlnav::render {
namespace {

using testing::CountNearAround;

TrainingLog Log() {
  TrainingLog log;
  log.threshold = 400;
  for (int e = 1; e <= 200; ++e) {
    const double eval = e % 50 == 0 ? 2.0 * e : std::nan("");
    log.episodes.push_back({.episode = e,
                            .reward = double(e),
                            .running_average = double(e) - 10,
                            .eval_score = eval,
                            .q0 = 100.0});
  }
  return log;
}

TEST(TrainingCurve, DrawsEverySeriesWhereItsDataIs) {
  const Style st;
  const Figure f = DrawTrainingCurve(Log(), st);
  ASSERT_EQ(f.panels.size(), 1u);
  const AxisMap& m = f.panels[0];
  EXPECT_EQ(f.image.width, st.width_px);
  // Evaluation marker at (100, 200), the Q0 line at 100, the dashed threshold at 400.
  EXPECT_GT(CountNearAround(f.image, st.eval_score, m.ToPixel({100, 200}), 1), 0);
  EXPECT_GT(CountNearAround(f.image, st.q0, m.ToPixel({30, 100}), 1), 0);
  int dashes = 0;
  for (int e = 10; e < 190; ++e) {
    dashes += CountNearAround(f.image, st.threshold, m.ToPixel({double(e), 400}), 0, 20) > 0;
  }
  EXPECT_GT(dashes, 50);   // dashes
  EXPECT_LT(dashes, 170);  // and gaps
  // No evaluation marker where no evaluation was run.
  EXPECT_EQ(CountNearAround(f.image, st.eval_score, m.ToPixel({75, 150}), 2), 0);
  ASSERT_EQ(f.legend.size(), 5u);
  EXPECT_EQ(f.legend[2].color, st.eval_score);
  EXPECT_LE(f.legend_box.y + f.legend_box.height, m.area().y);  // above the plot
}

TEST(TrainingCurve, BadInputIsRejected) {
  EXPECT_THROW(DrawTrainingCurve(TrainingLog{}), std::invalid_argument);
  TrainingLog log = Log();
  log.episodes[3].reward = std::nan("");
  try {
    DrawTrainingCurve(log);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("episodes[3].reward"), std::string::npos) << e.what();
  }
  log = Log();
  log.episodes[5].episode = 2;
  EXPECT_THROW(DrawTrainingCurve(log), std::invalid_argument);
}

TEST(TrainingCurve, NoThresholdNoEvaluationStillDraws) {
  TrainingLog log;
  log.threshold = std::nan("");
  log.episodes = {{.episode = 1,
                   .reward = 5,
                   .running_average = std::nan(""),
                   .eval_score = std::nan(""),
                   .q0 = std::nan("")}};
  const Figure f = DrawTrainingCurve(log);
  EXPECT_EQ(f.legend.size(), 1u);
}

}  // namespace
}  // namespace rlnav::render
