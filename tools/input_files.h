// The input files of the command line that are not scenarios or records: `rollout`'s ACTIONS.csv
// and `eval --seeds`'s starts file. Readers only; their commands are rollout_command.cpp and
// eval_command.cpp (fuzz/ fuzzes them through this header).
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "rlnav/env/config.h"
#include "rlnav/io/file_io.h"

namespace rlnav::tools {

/// Normalised actions [a_force, a_torque], indexed [step * num_robots + robot].
struct ActionTable {
  long num_steps = 0;
  std::vector<std::array<double, 2>> actions;
};

/// Reads ACTIONS.csv: header step,robot,a_force,a_torque (any order), one row per robot of
/// `world` per step, steps 0..N-1 consecutive, the rows of one step in any robot order. Throws
/// InputError naming the file, line and column of a malformed row.
ActionTable ReadActions(const std::filesystem::path& path, const WorldConfig& world);

/// One start of an episode: one pose per world robot (the robot's, or the leader's then the
/// follower's), as RunEpisode takes it.
using StartPoses = std::vector<Pose2>;

/// The most an `eval --seeds` file may have: 4 MiB. Its most useful starts, one per episode of the
/// largest evaluation (10,000), take ~1.3 MB as leader+follower poses written to 17 digits.
inline constexpr FileSizeLimit kStartsFileSizeLimit{std::uintmax_t{4} << 20, "a starts file"};

/// Reads an `eval --seeds` file: one start per line, "x,y,theta" or with `two_poses`
/// "xL,yL,thetaL,xF,yF,thetaF"; `#` starts a comment, blank lines are skipped, a UTF-8 BOM is
/// accepted. Each start is held to what evaluation.starts is (CheckStartPose): inside the
/// workspace and clear of the obstacles; `world` holds the robots (leader, then follower for two
/// poses). Throws UsageError "path:line: ..." for a malformed line and for a file without starts,
/// and InputError as ReadTextFile (not a regular file, larger than kStartsFileSizeLimit).
std::vector<StartPoses> ReadStarts(const std::filesystem::path& path, bool two_poses,
                                   const WorldConfig& world, double follower_radius);

}  // namespace rlnav::tools
