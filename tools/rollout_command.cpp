// `rlnav rollout`: open-loop replay of an action file in a world, writing the trajectory (and
// optionally the encoder input) of every robot at every control step. No rewards, no episode end.
#include <algorithm>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "input_files.h"
#include "rlnav/env/lidar.h"
#include "rlnav/env/world.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"
#include "rlnav/scenarios/world_yaml.h"
#include "run_directory.h"

namespace rlnav::tools {
namespace {

struct RolloutOptions {
  std::string world;
  std::string actions;
  std::string out;
  bool sensor = false;
};

std::vector<std::string> TrajectoryColumns(int sensor_rows, int lidar_rays) {
  std::vector<std::string> columns = {"t", "robot", "x", "y", "theta", "v", "omega", "d_min"};
  for (int i = 0; i < sensor_rows; ++i) {
    const std::string o = "o" + std::to_string(i);
    columns.push_back(o + "_dx");
    columns.push_back(o + "_dy");
    columns.push_back(o + "_d");
  }
  for (int i = 0; i < lidar_rays; ++i)
    columns.push_back("lidar_" + std::to_string(i));
  return columns;
}

void RunRollout(const RolloutOptions& options) {
  const std::filesystem::path out_path(options.out);
  const std::filesystem::path out_dir = out_path.parent_path();
  if (!out_dir.empty() && !std::filesystem::is_directory(out_dir)) {
    throw UsageError("--out: directory '" + out_dir.string() + "' does not exist");
  }
  // A FIFO, a device or /dev/stdout is refused before the rollout, not after it, and so is an
  // output that would replace an input.
  PrepareOutputFile(out_path);
  CheckDistinctFiles({{"--world", options.world}, {"--actions", options.actions}},
                     {{"--out", out_path}});
  const WorldConfig config = LoadWorldYaml(options.world);
  const ActionTable table = ReadActions(options.actions, config);

  World world(config);
  const int num_robots = world.num_robots();
  const int sensor_rows = options.sensor ? config.sensor.max_rows : 0;
  // With --sensor, the range sensors too: as many lidar_i columns as the robot with the most rays
  // has; a robot without a sensor, or with fewer rays, leaves the rest empty ("does not apply").
  int lidar_rays = 0;
  if (options.sensor) {
    for (const RobotConfig& r : config.robots)
      if (r.lidar) lidar_rays = std::max(lidar_rays, r.lidar->rays);
  }
  CsvWriter out(TrajectoryColumns(sensor_rows, lidar_rays));
  EdgeReading reading;
  LidarScan scan;
  auto write_rows = [&] {
    for (int i = 0; i < num_robots; ++i) {
      const RobotState s = world.robot_state(i);
      world.Sense(i, &reading);
      out.Add(world.time()).Add(std::string_view(config.robots[static_cast<std::size_t>(i)].name));
      out.Add(s.x).Add(s.y).Add(s.theta).Add(s.v).Add(s.omega).Add(reading.d_min);
      for (int k = 0; k < sensor_rows; ++k) {
        out.Add(reading.rows(k, 0)).Add(reading.rows(k, 1)).Add(reading.rows(k, 2));
      }
      const std::optional<LidarConfig>& lidar = config.robots[static_cast<std::size_t>(i)].lidar;
      int written = 0;
      if (lidar_rays > 0 && lidar) {
        // The exact ranges: a rollout replays the world, with no episode seed to draw noise from.
        CastLidar(world, i, *lidar, &scan);
        for (double r : scan.ranges)
          out.Add(r);
        written = lidar->rays;
      }
      for (int k = written; k < lidar_rays; ++k)
        out.Add(std::string_view());
      out.EndRow();
    }
  };

  write_rows();
  long failed_at = -1;
  for (long n = 0; n < table.num_steps; ++n) {
    for (int i = 0; i < num_robots; ++i) {
      const auto& a = table.actions[static_cast<std::size_t>(n * num_robots + i)];
      world.SetAction(i, a[0], a[1]);
    }
    world.Step();
    if (failed_at < 0 && world.numerical_failure()) failed_at = n;
    write_rows();
  }
  out.Save(out_path);
  if (failed_at >= 0) {
    // The trajectory is written (its non-finite rows show where); the run still failed.
    throw std::runtime_error("rollout: non-finite robot state in control step " +
                             std::to_string(failed_at) + "; " + options.out + " was written");
  }
}

}  // namespace

void RegisterRollout(CLI::App& app) {
  auto options = std::make_shared<RolloutOptions>();
  auto* cmd = app.add_subcommand(
      "rollout",
      "Open-loop replay: apply ACTIONS.csv (step,robot,a_force,a_torque; one row per robot per "
      "control step) in WORLD.yaml and write every robot's state at every control step, t = 0 "
      "included, to TRAJ.csv (t,robot,x,y,theta,v,omega,d_min[,o{i}_dx,o{i}_dy,o{i}_d]"
      "[,lidar_{i}])");
  cmd->add_option("--world", options->world, "WORLD.yaml (see docs/world_yaml.md)")->required();
  cmd->add_option("--actions", options->actions, "ACTIONS.csv, normalised actions in [-1, 1]")
      ->required();
  cmd->add_option("--out", options->out, "TRAJ.csv to write (atomically)")->required();
  cmd->add_flag("--sensor", options->sensor,
                "Append the encoder input of each robot (sensor.max_rows x [dx, dy, d]) and the "
                "ranges of the robots' range sensors (lidar_0 ...; docs/sensors.md)");
  cmd->callback([options] { RunRollout(*options); });
}

}  // namespace rlnav::tools
