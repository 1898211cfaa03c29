// What `rlnav run` and `rlnav eval` share beyond the run layer (tools/episodes.cpp): the images
// drawn from records.
#include "episodes.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scratch_dir.h"

#include "rlnav/eval/episode_runner.h"
#include "rlnav/render/image.h"
#include "rlnav/run/policies.h"

namespace rlnav::tools {
namespace {

namespace fs = std::filesystem;

TEST(WriteEpisodeImagesTest, ATrajectoryPlotAndOnePanelPerSeries) {
  std::unique_ptr<EnvBase> env = Build(BuiltinScenario("navigation")).TakeEnv();
  NamedPolicy policy = MakeNamedPolicy("go-to-goal", env->observation_space().size());
  EpisodeRecorder recorder;
  std::vector<EpisodeRecord> records;
  for (std::uint64_t seed : {1u, 2u})
    records.push_back(RunEpisode(*env, *policy.policy, seed, {}, recorder));
  const fs::path dir = test::CaseDirectory("rlnav_episodes_");
  WriteEpisodeImages(records, "two episodes", dir / "t.png", dir / "s.png");
  const render::Image trajectory = render::ReadImage(dir / "t.png");
  EXPECT_EQ(trajectory.width, 1200);
  EXPECT_EQ(trajectory.height, 900);
  const render::Image series = render::ReadImage(dir / "s.png");
  EXPECT_EQ(series.width, 1200);
  EXPECT_EQ(series.height, 5 * 160 + 120);  // x, y, theta, v, omega: taller than the default 900
  EXPECT_THROW(WriteEpisodeImages(records, "x", dir / "missing" / "t.png", dir / "s2.png"),
               std::exception);

  // 90 episodes do not fit a legend beside the plot (rlnav run --episodes 40 of a formation
  // failed with "too small for the legend"): the first kMaxLegendEntries are drawn.
  std::vector<EpisodeRecord> many(90, records[0]);
  ASSERT_NO_THROW(WriteEpisodeImages(many, "many", dir / "t90.png", dir / "s90.png"));
  EXPECT_EQ(render::ReadImage(dir / "t90.png").width, 1200);
  EXPECT_EQ(render::ReadImage(dir / "t90.png").rgb, [&] {
    WriteEpisodeImages(std::span(many).first(kMaxLegendEntries), "many (first 40 of 90 episodes)",
                       dir / "t40.png", dir / "s40.png");
    return render::ReadImage(dir / "t40.png").rgb;
  }());
}

}  // namespace
}  // namespace rlnav::tools
