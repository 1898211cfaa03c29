// The collision dataset: the Eq. 3.12 label rule against hand-made scenes, the sampled inputs
// against the §4 sensor contract, the CSV round trip and its located errors, and determinism.
#include "rlnav/encoder/collision_dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "error_of.h"
#include "rlnav/io/input_error.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

ObstacleGeometry Circle(double x, double y, double r) {
  ObstacleGeometry o;
  o.center = {x, y};
  o.radius = r;
  return o;
}

// Robot at (1, 2) heading 30 degrees; positions along and beside its path in its own frame.
const Pose2 kPose{1.0, 2.0, std::numbers::pi / 6.0};
ObstacleGeometry InRobotFrame(double ahead, double left, double r) {
  const double c = std::cos(kPose.theta);
  const double s = std::sin(kPose.theta);
  return Circle(kPose.x + c * ahead - s * left, kPose.y + s * ahead + c * left, r);
}

bool Collides(const ObstacleGeometry& o) {
  const CollisionDatasetConfig config;
  const std::vector<ObstacleGeometry> obstacles = {o};
  return RolloutCollides(config, kPose, obstacles);
}

// The rollout covers v_sim * horizon = 1.0 m, so reach = 1.0 + d_safe + r ahead is the boundary.
TEST(RolloutCollidesTest, HeadOnInsideTheHorizonCollides) {
  EXPECT_TRUE(Collides(InRobotFrame(1.5, 0.0, 0.4)));  // 1.5 < 1.0 + 0.25 + 0.4
  EXPECT_TRUE(Collides(InRobotFrame(1.0 + 0.25 + 0.4 - 1e-6, 0.0, 0.4)));
}

TEST(RolloutCollidesTest, HeadOnJustBeyondTheHorizonIsSafe) {
  EXPECT_FALSE(Collides(InRobotFrame(1.0 + 0.25 + 0.4 + 1e-6, 0.0, 0.4)));
  EXPECT_FALSE(Collides(InRobotFrame(1.0 + 0.25 + 0.8 + 1e-6, 0.0, 0.8)));
  EXPECT_TRUE(Collides(InRobotFrame(1.0 + 0.25 + 0.8 - 1e-6, 0.0, 0.8)));
}

TEST(RolloutCollidesTest, BehindTheRobotIsSafe) {
  EXPECT_FALSE(Collides(InRobotFrame(-1.0, 0.0, 0.5)));  // 1.0 > 0.25 + 0.5 at t = 0
  EXPECT_FALSE(Collides(InRobotFrame(-0.8, 0.3, 0.3)));
}

TEST(RolloutCollidesTest, BesideThePathWithinTheMarginCollides) {
  // Lateral offset d_safe + r - 1 mm from the path at 0.5 m ahead: within reach.
  EXPECT_TRUE(Collides(InRobotFrame(0.5, 0.25 + 0.3 - 1e-3, 0.3)));
  EXPECT_TRUE(Collides(InRobotFrame(0.5, -(0.25 + 0.3 - 1e-3), 0.3)));
  // 1 mm outside the margin on either side: safe.
  EXPECT_FALSE(Collides(InRobotFrame(0.5, 0.25 + 0.3 + 1e-3, 0.3)));
  EXPECT_FALSE(Collides(InRobotFrame(0.5, -(0.25 + 0.3 + 1e-3), 0.3)));
}

TEST(RolloutCollidesTest, AnyOfSeveralObstaclesAndTheParametersCount) {
  const CollisionDatasetConfig config;
  std::vector<ObstacleGeometry> obstacles = {InRobotFrame(-2.0, 0.0, 0.5),
                                             InRobotFrame(3.0, 3.0, 0.5)};
  EXPECT_FALSE(RolloutCollides(config, kPose, obstacles));
  obstacles.push_back(InRobotFrame(1.2, 0.1, 0.2));
  EXPECT_TRUE(RolloutCollides(config, kPose, obstacles));
  // A shorter horizon (0.5 m travelled) no longer reaches it: 1.2 - 0.5 > 0.25 + 0.2.
  CollisionDatasetConfig short_horizon = config;
  short_horizon.horizon = 1.0;
  EXPECT_FALSE(RolloutCollides(short_horizon, kPose, obstacles));
  // A wider margin does.
  short_horizon.d_safe = 0.6;
  EXPECT_TRUE(RolloutCollides(short_horizon, kPose, obstacles));
}

CollisionDatasetConfig SmallConfig(int samples) {
  CollisionDatasetConfig config;
  config.num_samples = samples;
  return config;
}

TEST(GenerateCollisionDatasetTest, SamplesFollowTheSensorContract) {
  const CollisionDataset data = GenerateCollisionDataset(SmallConfig(2000), 5);
  ASSERT_EQ(data.size(), 2000);
  ASSERT_EQ(data.inputs.cols(), 30);
  std::set<int> counts;
  for (int i = 0; i < data.size(); ++i) {
    const EdgeMatrix m = data.Sample(i);
    int padding = 0;
    while (padding < 10 && m(padding, 0) == 0.0 && m(padding, 1) == 0.0 && m(padding, 2) == 10.0)
      ++padding;
    const int present = 10 - padding;
    counts.insert(present);
    ASSERT_GE(present, 1) << "sample " << i;
    for (int r = padding; r < 10; ++r) {
      // Centres were redrawn until the robot disc was clear: d_edge > r_robot.
      EXPECT_GT(m(r, 2), 0.10) << "sample " << i << " row " << r;
      EXPECT_NEAR(std::hypot(m(r, 0), m(r, 1)), m(r, 2), 1e-9) << "sample " << i;
      if (r > padding) {
        EXPECT_LE(m(r, 2), m(r - 1, 2)) << "sample " << i << " row " << r;
      }
    }
    EXPECT_TRUE(data.labels[static_cast<std::size_t>(i)] <= 1);
  }
  // Every obstacle count 1..10 occurs.
  EXPECT_EQ(counts.size(), 10u);
  EXPECT_EQ(*counts.begin(), 1);
  EXPECT_EQ(*counts.rbegin(), 10);
}

// The label agrees with the geometry the input shows: an obstacle whose nearest boundary point
// lies straight ahead within the travelled 1.0 m + d_safe is a collision whatever its radius,
// and one whose boundary is more than 1.0 + d_safe away from the robot centre cannot be one.
TEST(GenerateCollisionDatasetTest, LabelsAgreeWithTheVisibleGeometry) {
  const CollisionDataset data = GenerateCollisionDataset(SmallConfig(5000), 6);
  int checked_positive = 0;
  int checked_negative = 0;
  for (int i = 0; i < data.size(); ++i) {
    const EdgeMatrix m = data.Sample(i);
    bool surely_hit = false;
    double nearest = m(9, 2);
    for (int r = 0; r < 10; ++r) {
      const bool ahead = m(r, 0) > 0.0 && std::abs(m(r, 1)) < 0.01 && m(r, 2) < 1.0 + 0.25;
      surely_hit = surely_hit || ahead;
    }
    const int label = data.labels[static_cast<std::size_t>(i)];
    if (surely_hit) {
      EXPECT_EQ(label, 1) << "sample " << i;
      ++checked_positive;
    }
    if (nearest > 1.0 + 0.25 + 1e-9) {
      EXPECT_EQ(label, 0) << "sample " << i;
      ++checked_negative;
    }
  }
  EXPECT_GT(checked_positive, 5);
  EXPECT_GT(checked_negative, 3000);
}

TEST(GenerateCollisionDatasetTest, PositiveFractionIsPlausible) {
  // About 10 % at the SPEC defaults (docs/encoder.md reports 9.90 % for seed 1).
  const CollisionDataset data = GenerateCollisionDataset(SmallConfig(20000), 1);
  EXPECT_GT(data.positive_fraction(), 0.08);
  EXPECT_LT(data.positive_fraction(), 0.12);
  EXPECT_EQ(data.num_positive(),
            static_cast<int>(std::count(data.labels.begin(), data.labels.end(), 1)));
  // More and larger obstacles make collisions more frequent.
  CollisionDatasetConfig dense = SmallConfig(20000);
  dense.min_obstacles = 10;
  dense.min_radius = dense.max_radius = 0.8;
  EXPECT_GT(GenerateCollisionDataset(dense, 1).positive_fraction(), 0.2);
}

TEST(GenerateCollisionDatasetTest, DeterministicBySeed) {
  const CollisionDataset a = GenerateCollisionDataset(SmallConfig(500), 42);
  const CollisionDataset b = GenerateCollisionDataset(SmallConfig(500), 42);
  const CollisionDataset c = GenerateCollisionDataset(SmallConfig(500), 43);
  EXPECT_TRUE(a.inputs == b.inputs);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_FALSE(a.inputs == c.inputs);
  // A prefix does not depend on the sample count.
  const CollisionDataset prefix = GenerateCollisionDataset(SmallConfig(100), 42);
  EXPECT_TRUE(prefix.inputs == a.inputs.topRows(100));
}

TEST(GenerateCollisionDatasetTest, RejectsBadConfigNamingTheField) {
  CollisionDatasetConfig c = SmallConfig(10);
  c.max_obstacles = 11;
  EXPECT_THROW(
      {
        try {
          GenerateCollisionDataset(c, 1);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("max_obstacles"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  c = SmallConfig(10);
  c.horizon = 2.01;
  EXPECT_THROW(Validate(c), std::invalid_argument);
  c = SmallConfig(0);
  EXPECT_THROW(Validate(c), std::invalid_argument);
  c = SmallConfig(10);
  c.min_radius = -0.1;
  EXPECT_THROW(Validate(c), std::invalid_argument);
}

TEST(SplitDatasetTest, EightyTwentyDisjointAndSeeded) {
  const DatasetSplit s = SplitDataset(1000, 0.8, 3);
  ASSERT_EQ(s.train.size(), 800u);
  ASSERT_EQ(s.validation.size(), 200u);
  std::vector<int> all = s.train;
  all.insert(all.end(), s.validation.begin(), s.validation.end());
  std::sort(all.begin(), all.end());
  for (int i = 0; i < 1000; ++i)
    ASSERT_EQ(all[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(SplitDataset(1000, 0.8, 3).train, s.train);
  EXPECT_NE(SplitDataset(1000, 0.8, 4).train, s.train);
  EXPECT_THROW(SplitDataset(10, 1.5, 1), std::invalid_argument);
}

TEST(UniformIndexTest, InRangeAndRoughlyUniform) {
  std::mt19937_64 rng(9);
  std::vector<int> histogram(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const std::uint64_t k = internal::UniformIndex(rng, 7);
    ASSERT_LT(k, 7u);
    ++histogram[k];
  }
  for (int h : histogram) {
    EXPECT_NEAR(h, 10000, 400);  // > 4 standard deviations (sqrt(10000 * 6/7) = 93)
  }
  EXPECT_EQ(internal::UniformIndex(rng, 1), 0u);
}

class DatasetCsvTest : public test::ScratchDirTest {
 protected:
  // The message of the InputError that loading `text` throws ("" if it loads).
  std::string LoadError(const std::string& text) const {
    return test::ErrorOf<InputError>([&] { LoadCollisionDatasetCsv(Write("data.csv", text)); });
  }

  static std::string Header() {
    std::string h;
    for (const std::string& c : CollisionDatasetColumns(10)) {
      if (!h.empty()) h += ',';
      h += c;
    }
    return h + "\n";
  }
  static std::string Row(const std::string& label, const std::string& first = "0") {
    std::string row = first;
    for (int k = 1; k < 30; ++k)
      row += k % 3 == 2 ? ",10" : ",0";
    row += ',';
    row += label;
    return row + "\n";
  }
};

TEST_F(DatasetCsvTest, ColumnsAreNamedAsDocumented) {
  const std::vector<std::string> c = CollisionDatasetColumns(10);
  ASSERT_EQ(c.size(), 31u);
  EXPECT_EQ(c[0], "o0_dx");
  EXPECT_EQ(c[1], "o0_dy");
  EXPECT_EQ(c[2], "o0_d");
  EXPECT_EQ(c[29], "o9_d");
  EXPECT_EQ(c[30], "label");
}

TEST_F(DatasetCsvTest, RoundTripIsExact) {
  const CollisionDataset data = GenerateCollisionDataset(SmallConfig(300), 8);
  const fs::path p = dir_ / "round.csv";
  SaveCollisionDatasetCsv(data, p);
  const CollisionDataset back = LoadCollisionDatasetCsv(p);
  EXPECT_EQ(back.rows, 10);
  EXPECT_TRUE(back.inputs == data.inputs);  // %.17g parses back to the same doubles
  EXPECT_EQ(back.labels, data.labels);
  // No temporary left beside the file.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(DatasetCsvTest, AcceptsColumnsInAnyOrderAndForeignFiles) {
  // label first, then the inputs; CRLF line ends and quoted numbers are allowed by the dialect.
  std::string header = "label";
  for (const std::string& c : CollisionDatasetColumns(10)) {
    if (c != "label") header += "," + c;
  }
  std::string row = "1,\"0.5\"";
  for (int k = 1; k < 30; ++k)
    row += ",2";
  const fs::path p = Write("data.csv", header + "\r\n" + row + "\r\n");
  const CollisionDataset data = LoadCollisionDatasetCsv(p);
  ASSERT_EQ(data.size(), 1);
  EXPECT_EQ(data.labels[0], 1);
  EXPECT_EQ(data.inputs(0, 0), 0.5);
  EXPECT_EQ(data.inputs(0, 29), 2.0);
}

TEST_F(DatasetCsvTest, MalformedInputIsReportedWithFileLineAndColumn) {
  const std::string file = (dir_ / "data.csv").string();
  EXPECT_EQ(LoadError(Header() + Row("0") + Row("2")), file + ":3: label: expected 0 or 1, got 2");
  EXPECT_EQ(LoadError(Header() + Row("0", "nan")),
            file + ":2: o0_dx: expected a finite number, got 'nan'");
  EXPECT_EQ(LoadError(Header() + Row("x")), file + ":2: label: expected an integer, got 'x'");
  EXPECT_EQ(LoadError(Header() + Row("0") + "1,2,3\n").rfind(file + ":3:", 0), 0u);
  EXPECT_NE(LoadError(Header()).find("no"), std::string::npos);
  // A missing and an unexpected column.
  std::string short_header = Header();
  short_header.replace(short_header.find(",label"), 6, "");
  EXPECT_NE(LoadError(short_header + "0\n").find("label"), std::string::npos);
  EXPECT_NE(LoadError("extra," + Header() + "1," + Row("0")).find("extra: unexpected column"),
            std::string::npos);
  EXPECT_THROW(LoadCollisionDatasetCsv(dir_ / "missing.csv"), InputError);
}

}  // namespace
}  // namespace rlnav
