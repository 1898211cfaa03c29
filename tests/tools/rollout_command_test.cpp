// `rlnav rollout` end to end: the binary is run on small files and its TRAJ.csv and exit codes are
// checked against closed forms and the documented messages.
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

// Robot a at the origin heading +x; robot b at rest at (0, 5); a circle of radius 0.5 at (3, 0).
// 10 substeps of 0.01 s per 0.1 s control step.
constexpr const char* kWorld = R"(physics: {control_dt: 0.1, substeps: 10}
robots:
  - {name: a, pose: [0, 0, 0]}
  - {name: b, pose: [0, 5, 1.5]}
obstacles:
  - {center: [3, 0], radius: 0.5}
)";

class RolloutCommandTest : public test::CommandTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    Write("world.yaml", kWorld);
  }

  // Runs `rlnav rollout` with `args` (paths relative to the test directory are made absolute).
  test::CommandResult Rollout(const std::string& args) { return Run("rollout " + args); }

  test::CommandResult RolloutActions(const std::string& actions_csv,
                                     const std::string& extra = "") {
    Write("actions.csv", actions_csv);
    return Rollout("--world world.yaml --actions actions.csv --out traj.csv " + extra);
  }
};

// x after n substeps of semi-implicit Euler from rest at acceleration acc: v_k = k acc h,
// x_n = sum_k v_k h = acc h^2 n (n + 1) / 2.
double SemiImplicitEulerX(double acc, double h, int n) {
  return acc * h * h * n * (n + 1) / 2.0;
}

TEST_F(RolloutCommandTest, ConstantForceTrajectoryMatchesTheClosedForm) {
  // The rows of one step may come in any robot order; actions are clipped to [-1, 1].
  const test::CommandResult run = RolloutActions(
      "step,robot,a_force,a_torque\n"
      "0,a,1,0\n0,b,0,0\n"
      "1,b,0,0\n1,a,1,0\n"
      "2,a,3.5,0\n2,b,0,0\n");
  ASSERT_EQ(run.code, 0) << run.err;
  CsvReader traj = CsvReader::Load(dir_ / "traj.csv");
  EXPECT_EQ(traj.header(),
            (std::vector<std::string>{"t", "robot", "x", "y", "theta", "v", "omega", "d_min"}));
  const int t = traj.RequireColumn("t");
  const int robot = traj.RequireColumn("robot");
  const int x = traj.RequireColumn("x");
  const int y = traj.RequireColumn("y");
  const int theta = traj.RequireColumn("theta");
  const int v = traj.RequireColumn("v");
  const int d_min = traj.RequireColumn("d_min");
  int rows = 0;
  const double h = 0.01;
  while (traj.Next()) {
    const int step = rows / 2;
    SCOPED_TRACE("line " + std::to_string(traj.line()));
    EXPECT_NEAR(traj.FiniteDouble(t), 0.1 * step, 1e-15);
    if (rows % 2 == 0) {
      ASSERT_EQ(traj.Field(robot), "a");
      const double expected_x = SemiImplicitEulerX(1.0, h, 10 * step);
      EXPECT_NEAR(traj.FiniteDouble(x), expected_x, 1e-15);
      EXPECT_EQ(traj.FiniteDouble(y), 0.0);
      EXPECT_EQ(traj.FiniteDouble(theta), 0.0);
      EXPECT_NEAR(traj.FiniteDouble(v), 0.1 * step, 1e-15);
      // Edge distance to the circle straight ahead: 3 - 0.5 - x.
      EXPECT_NEAR(traj.FiniteDouble(d_min), 2.5 - expected_x, 1e-12);
      if (step == 1) {
        EXPECT_NEAR(traj.FiniteDouble(x), 0.0055, 1e-15);
      }
    } else {
      ASSERT_EQ(traj.Field(robot), "b");
      EXPECT_EQ(traj.FiniteDouble(x), 0.0);  // at rest, never pushed
      EXPECT_EQ(traj.FiniteDouble(y), 5.0);
      EXPECT_NEAR(traj.FiniteDouble(theta), 1.5, 1e-15);  // read back from Bullet's quaternion
    }
    ++rows;
  }
  EXPECT_EQ(rows, 2 * (3 + 1));  // N + 1 rows per robot, t = 0 included
}

TEST_F(RolloutCommandTest, SensorColumnsHoldTheEncoderInput) {
  const test::CommandResult run =
      RolloutActions("step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n", "--sensor");
  ASSERT_EQ(run.code, 0) << run.err;
  CsvReader traj = CsvReader::Load(dir_ / "traj.csv");
  ASSERT_EQ(traj.header().size(), 8u + 30u);
  EXPECT_EQ(traj.header()[8], "o0_dx");
  EXPECT_EQ(traj.header()[9], "o0_dy");
  EXPECT_EQ(traj.header()[10], "o0_d");
  EXPECT_EQ(traj.header().back(), "o9_d");
  ASSERT_TRUE(traj.Next());  // t = 0, robot a
  // One obstacle: nine padding rows [0, 0, 10] first, the obstacle last, 2.5 m straight ahead.
  for (int i = 0; i < 9; ++i) {
    std::string o = "o";
    o += std::to_string(i);
    EXPECT_EQ(traj.Double(traj.RequireColumn(o + "_d")), 10.0);
    EXPECT_EQ(traj.Double(traj.RequireColumn(o + "_dx")), 0.0);
  }
  EXPECT_NEAR(traj.Double(traj.RequireColumn("o9_dx")), 2.5, 1e-12);
  EXPECT_NEAR(traj.Double(traj.RequireColumn("o9_dy")), 0.0, 1e-12);
  EXPECT_NEAR(traj.Double(traj.RequireColumn("o9_d")), 2.5, 1e-12);
  EXPECT_EQ(traj.Double(traj.RequireColumn("o9_d")), traj.Double(traj.RequireColumn("d_min")));
}

// A robot's range sensor (docs/sensors.md) as lidar_i columns with --sensor: robot a's four rays
// at 0, 90, 180 and 270 degrees meet the circle 2.5 m ahead, robot b's disc 4.9 m to the left,
// and nothing (range_max 6); robot b carries no sensor and leaves its lidar columns empty.
TEST_F(RolloutCommandTest, SensorColumnsHoldTheRangeSensorsRanges) {
  Write("world.yaml", R"(robots:
  - {name: a, pose: [0, 0, 0], lidar: {rays: 4, angle_min: 0, angle_max: 4.71238898038469,
                                       range_max: 6}}
  - {name: b, pose: [0, 5, 1.5]}
obstacles:
  - {center: [3, 0], radius: 0.5}
)");
  const test::CommandResult run =
      RolloutActions("step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n", "--sensor");
  ASSERT_EQ(run.code, 0) << run.err;
  CsvReader traj = CsvReader::Load(dir_ / "traj.csv");
  ASSERT_EQ(traj.header().size(), 8u + 30u + 4u);
  EXPECT_EQ(traj.header()[38], "lidar_0");
  EXPECT_EQ(traj.header().back(), "lidar_3");
  ASSERT_TRUE(traj.Next());  // t = 0, robot a
  EXPECT_NEAR(traj.Double(38), 2.5, 1e-9);
  EXPECT_NEAR(traj.Double(39), 4.9, 1e-9);
  EXPECT_EQ(traj.Double(40), 6.0);
  EXPECT_EQ(traj.Double(41), 6.0);
  ASSERT_TRUE(traj.Next());  // robot b: no sensor
  for (int k = 38; k < 42; ++k)
    EXPECT_EQ(traj.Field(k), "") << k;
  // Without --sensor there are no sensor columns at all.
  ASSERT_EQ(RolloutActions("step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n").code, 0);
  EXPECT_EQ(CsvReader::Load(dir_ / "traj.csv").header().size(), 8u);
  // A lidar's settings are checked with the file's line.
  Write("world.yaml", "robots:\n  - {name: a, pose: [0, 0, 0], lidar: {rays: 0}}\n");
  const test::CommandResult bad = RolloutActions("step,robot,a_force,a_torque\n0,a,0,0\n");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("world.yaml:2:"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("lidar.rays"), std::string::npos) << bad.err;
  Write("world.yaml",
        "robots:\n  - {name: a, pose: [0, 0, 0], lidar: {angle_min: -4, angle_max: 4}}\n");
  const test::CommandResult wide = RolloutActions("step,robot,a_force,a_torque\n0,a,0,0\n");
  EXPECT_EQ(wide.code, 2);
  EXPECT_NE(wide.err.find("a field of view of at most 2 pi"), std::string::npos) << wide.err;
}

TEST_F(RolloutCommandTest, NoObstaclesGiveInfiniteDmin) {
  Write("world.yaml", "robots:\n  - {name: a, pose: [0, 0, 0]}\n");
  const test::CommandResult run =
      RolloutActions("step,robot,a_force,a_torque\n");  // N = 0: the t = 0 row only
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(ReadTextFile(dir_ / "traj.csv"),
            "t,robot,x,y,theta,v,omega,d_min\n0,a,0,0,0,0,0,inf\n");
}

TEST_F(RolloutCommandTest, OutputIsReplacedWholeAndNoTemporaryIsLeft) {
  Write("traj.csv", std::string(10000, 'x'));
  const test::CommandResult run = RolloutActions("step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n");
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string traj = ReadTextFile(dir_ / "traj.csv");
  EXPECT_EQ(traj.rfind("t,robot,x,", 0), 0u);
  EXPECT_EQ(traj.find("xx"), std::string::npos);
  EXPECT_LT(traj.size(), 1000u);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const fs::path name = entry.path().filename();
    const bool output = name == "stdout.txt" || name == "stderr.txt";
    EXPECT_EQ(entry.path().extension(), name == "world.yaml" ? ".yaml"
                                        : output             ? ".txt"
                                                             : ".csv")
        << entry.path();
  }
}

// Issue 14 item 8: a spreadsheet's byte order mark before the header is accepted.
TEST_F(RolloutCommandTest, AUtf8ByteOrderMarkIsAccepted) {
  const test::CommandResult run =
      RolloutActions("\xEF\xBB\xBFstep,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(ReadTextFile(dir_ / "traj.csv").rfind("t,robot,x,", 0), 0u);
}

// Issue 14 item 1: --out through a symlink writes its target; a FIFO or a device is refused and
// stays what it was.
TEST_F(RolloutCommandTest, OutputThroughALinkWritesItsTargetAndOtherFilesAreRefused) {
  Write("actions.csv", "step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n");
  Write("real.csv", "old\n");
  fs::create_symlink("real.csv", dir_ / "link.csv");
  test::CommandResult run = Rollout("--world world.yaml --actions actions.csv --out link.csv");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir_ / "link.csv")));
  EXPECT_EQ(ReadTextFile(dir_ / "real.csv").rfind("t,robot,x,", 0), 0u);

  ASSERT_EQ(::mkfifo((dir_ / "pipe").c_str(), 0600), 0);
  run = Rollout("--world world.yaml --actions actions.csv --out pipe");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("pipe: is a FIFO, not a regular file; refusing to replace it"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(dir_ / "pipe")));

  run = Rollout("--world world.yaml --actions actions.csv --out /dev/null");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("/dev/null: is a character device, not a regular file"), std::string::npos)
      << run.err;
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status("/dev/null")));
  run = Rollout("--world world.yaml --actions actions.csv --out ''");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("expected an output file name, got an empty path"), std::string::npos)
      << run.err;
}

// Issue 29 class 3: --out may not replace an input, also through a link; the input is kept.
TEST_F(RolloutCommandTest, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  const std::string actions = "step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n";
  Write("A.csv", actions);
  test::CommandResult run = Rollout("--world world.yaml --actions A.csv --out A.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("rlnav: error: --out: 'A.csv' is also --actions; an output may not "
                         "replace an input"),
            std::string::npos)
      << run.err;
  fs::create_symlink("A.csv", dir_ / "L.csv");
  run = Rollout("--world world.yaml --actions A.csv --out L.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--out: 'L.csv' is also --actions ('A.csv')"), std::string::npos)
      << run.err;
  EXPECT_EQ(ReadTextFile(dir_ / "A.csv"), actions);
  run = Rollout("--world world.yaml --actions A.csv --out ./world.yaml");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--out: './world.yaml' is also --world; an output may not"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(ReadTextFile(dir_ / "world.yaml"), kWorld);
}

struct BadInput {
  const char* name;
  const char* actions;  // ACTIONS.csv text; the world is kWorld unless `world` is set
  const char* message;  // expected substring of stderr
  const char* world = nullptr;
};

class RolloutBadInputTest : public RolloutCommandTest,
                            public ::testing::WithParamInterface<BadInput> {};

TEST_P(RolloutBadInputTest, ExitsTwoNamingFileLineAndField) {
  const BadInput& c = GetParam();
  if (c.world != nullptr) Write("world.yaml", c.world);
  const test::CommandResult run = RolloutActions(c.actions);
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_NE(run.err.find(c.message), std::string::npos)
      << "stderr: " << run.err << "expected: " << c.message;
  EXPECT_FALSE(fs::exists(dir_ / "traj.csv")) << "output written despite the error";
}

constexpr const char* kHeader = "step,robot,a_force,a_torque\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, RolloutBadInputTest,
    ::testing::Values(
        BadInput{"EmptyActions", "", "actions.csv:1: expected a header line, got an empty file"},
        BadInput{"MissingColumn", "step,robot,a_force\n0,a,1\n",
                 "actions.csv:1: missing column 'a_torque' (header: 'step,robot,a_force')"},
        BadInput{"ExtraColumn", "step,robot,a_force,a_torque,note\n",
                 "actions.csv:1: note: unexpected column (expected: step, robot, a_force, "
                 "a_torque)"},
        BadInput{"NanTorque", "step,robot,a_force,a_torque\n0,a,1,0\n0,b,1,nan\n",
                 "actions.csv:3: a_torque: expected a finite number, got 'nan'"},
        BadInput{"InfiniteForce", "step,robot,a_force,a_torque\n0,a,inf,0\n",
                 "actions.csv:2: a_force: expected a finite number, got 'inf'"},
        BadInput{"UnparsableForce", "step,robot,a_force,a_torque\n0,a,fast,0\n",
                 "actions.csv:2: a_force: expected a number, got 'fast'"},
        BadInput{"FractionalStep", "step,robot,a_force,a_torque\n0.5,a,1,0\n",
                 "actions.csv:2: step: expected an integer, got '0.5'"},
        BadInput{"WrongFieldCount", "step,robot,a_force,a_torque\n0,a,1\n",
                 "actions.csv:2: expected 4 fields (one per column), got 3"},
        BadInput{"UnknownRobot", "step,robot,a_force,a_torque\n0,c,1,0\n",
                 "actions.csv:2: robot: unknown robot 'c' (the world's robots: a, b)"},
        // Issue 14 item 2: this crashed (exit 139) indexing the action table at -2.
        BadInput{"FirstStepNegative", "step,robot,a_force,a_torque\n-1,a,0.5,0\n",
                 "actions.csv:2: step: expected a step >= 0, got -1"},
        BadInput{"NegativeStepLater", "step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n-1,a,0,0\n",
                 "actions.csv:4: step: expected a step >= 0, got -1"},
        BadInput{"SensorRowsHuge", kHeader,
                 "world.yaml:1:20: sensor.max_rows: expected <= 100, got 100000000",
                 "sensor: {max_rows: 100000000}\nrobots: [{name: a, pose: [0, 0, 0]}]\n"},
        BadInput{"FirstStepNotZero", "step,robot,a_force,a_torque\n1,a,1,0\n",
                 "actions.csv:2: step: expected the first step to be 0, got 1"},
        BadInput{"StepsOutOfOrder",
                 "step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n1,a,0,0\n1,b,0,0\n0,a,0,0\n",
                 "actions.csv:6: step: expected steps in increasing order, got step 0 after "
                 "step 1"},
        BadInput{"StepSkipped", "step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n2,a,0,0\n",
                 "actions.csv:4: step: expected step 1 after step 0, got 2"},
        BadInput{"RobotMissingFromAStep",
                 "step,robot,a_force,a_torque\n0,a,0,0\n1,a,0,0\n1,b,0,0\n",
                 "actions.csv:3: step: step 0 has no row for robot 'b' (expected one row per "
                 "robot per step)"},
        BadInput{"RobotMissingFromTheLastStep",
                 "step,robot,a_force,a_torque\n0,a,0,0\n0,b,0,0\n1,b,0,0\n",
                 "actions.csv:4: step 1 has no row for robot 'a' (expected one row per robot "
                 "per step; the file ends here)"},
        BadInput{"DuplicateRow", "step,robot,a_force,a_torque\n0,a,0,0\n0,a,1,0\n",
                 "actions.csv:3: robot: duplicate row for robot 'a' in step 0 (first on line 2)"},
        BadInput{"BadWorld", kHeader,
                 "world.yaml:2:21: robots[0].mass: expected 1e-06 <= value <= 1000000 (kg), got -1",
                 "robots:\n  - {name: a, mass: -1, pose: [0, 0, 0]}\n"},
        BadInput{"UnknownWorldKey", kHeader,
                 "world.yaml:1:11: physics.substep: unknown key (expected one of: control_dt, "
                 "substeps, obstacle_substep_sync)",
                 "physics: {substep: 3}\nrobots: [{name: a, pose: [0, 0, 0]}]\n"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });

TEST_F(RolloutCommandTest, UnreadableFilesExitTwo) {
  Write("actions.csv", kHeader);
  test::CommandResult run = Rollout("--world missing.yaml --actions actions.csv --out traj.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("missing.yaml: cannot read file: No such file or directory"),
            std::string::npos)
      << run.err;
  run = Rollout("--world world.yaml --actions missing.csv --out traj.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("missing.csv: cannot read file: No such file or directory"),
            std::string::npos)
      << run.err;
  run = Rollout("--world world.yaml --actions . --out traj.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find(".: cannot read file: is a directory"), std::string::npos) << run.err;
}

TEST_F(RolloutCommandTest, UsageErrorsExitTwo) {
  Write("actions.csv", kHeader);
  test::CommandResult run = Rollout("--world world.yaml --actions actions.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--out is required"), std::string::npos) << run.err;
  run = Rollout("--world world.yaml --actions actions.csv --out no_such_dir/traj.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--out: directory 'no_such_dir' does not exist"), std::string::npos)
      << run.err;
}

}  // namespace
}  // namespace rlnav
