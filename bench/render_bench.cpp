// Drawing cost of the render module. The headline case is the spec's: a trajectory plot of
// 20 episodes x 300 steps with 5 obstacles (two moving), target <= 50 ms.

#include <cmath>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "rlnav/render/plots.h"
#include "rlnav/render/video.h"

namespace {

using namespace rlnav::render;

// 20 spiral-in runs of 300 steps at 10 Hz towards the origin, 5 obstacles of which 2 move.
Scene BenchScene(int episodes, int steps) {
  Scene s;
  s.title = "20 episodes x 300 steps";
  for (int i = 0; i < 5; ++i) {
    Obstacle o;
    o.centre = {6.0 * std::cos(1.3 * i), 6.0 * std::sin(1.3 * i)};
    o.radius = 0.5 + 0.1 * i;
    if (i < 2) {
      for (int k = 0; k <= steps; ++k) {
        o.path_times.push_back(0.1 * k);
        o.path.emplace_back(o.centre.x(), o.centre.y() + 0.02 * k * (i == 0 ? 1 : -1));
      }
    }
    s.obstacles.push_back(o);
  }
  for (int e = 0; e < episodes; ++e) {
    RobotSeries r;
    r.name = "episode " + std::to_string(e + 1);
    const double a0 = 0.31 * e;
    for (int k = 0; k < steps; ++k) {
      const double u = double(k) / steps;
      const double rad = 9.0 * (1.0 - u);
      const double a = a0 + 2.0 * u;
      r.times.push_back(0.1 * k);
      r.poses.emplace_back(rad * std::cos(a), rad * std::sin(a), a + 1.5);
    }
    s.robots.push_back(std::move(r));
  }
  return s;
}

void BM_TrajectoryPlot_20x300_5obs(benchmark::State& state) {
  const Scene s = BenchScene(20, 300);
  for (auto _ : state) {
    Figure f = DrawTrajectoryPlot(s);
    benchmark::DoNotOptimize(f.image.rgb.data());
  }
}
BENCHMARK(BM_TrajectoryPlot_20x300_5obs)->Unit(benchmark::kMillisecond);

void BM_TrajectoryPlotAndPng_20x300_5obs(benchmark::State& state) {
  const Scene s = BenchScene(20, 300);
  for (auto _ : state) {
    auto bytes = EncodePng(DrawTrajectoryPlot(s).image);
    benchmark::DoNotOptimize(bytes.data());
  }
}
BENCHMARK(BM_TrajectoryPlotAndPng_20x300_5obs)->Unit(benchmark::kMillisecond);

void BM_TimeSeries_3panels_5x300(benchmark::State& state) {
  const Scene s = BenchScene(5, 300);
  TimeSeriesPlot p;
  p.panels = {Quantity::kX, Quantity::kY, Quantity::kTheta};
  p.robots = s.robots;
  for (auto _ : state) {
    Figure f = DrawTimeSeries(p);
    benchmark::DoNotOptimize(f.image.rgb.data());
  }
}
BENCHMARK(BM_TimeSeries_3panels_5x300)->Unit(benchmark::kMillisecond);

void BM_TrainingCurve_10000ep(benchmark::State& state) {
  TrainingLog log;
  log.threshold = 1600;
  for (int e = 1; e <= 10000; ++e) {
    const double trend = 1600 * (1 - std::exp(-e / 2000.0));
    log.episodes.push_back({.episode = e,
                            .reward = trend + 50 * std::sin(e),
                            .running_average = trend,
                            .eval_score = e % 50 == 0 ? trend : std::nan(""),
                            .q0 = 1500.0});
  }
  for (auto _ : state) {
    Figure f = DrawTrainingCurve(log);
    benchmark::DoNotOptimize(f.image.rgb.data());
  }
}
BENCHMARK(BM_TrainingCurve_10000ep)->Unit(benchmark::kMillisecond);

void BM_VideoFrame_5robots(benchmark::State& state) {
  // Whole 30 s episode at 10 fps (301 frames, 960x720 MJPG), reported per frame.
  const Scene s = BenchScene(5, 300);
  const auto path = std::filesystem::temp_directory_path() / "rlnav_render_bench.avi";
  int frames = 0;
  for (auto _ : state)
    frames += WriteEpisodeVideo(s, path, {}).frames;
  state.SetItemsProcessed(frames);  // items_per_second = frames per second
  std::filesystem::remove(path);
}
BENCHMARK(BM_VideoFrame_5robots)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
