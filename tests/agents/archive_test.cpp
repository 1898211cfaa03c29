#include "rlnav/agents/archive.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/factory.h"

namespace rlnav::agents {
namespace {

TEST(ArchiveTest, RoundTripKeepsEveryEntryBitExact) {
  ArchiveWriter out;
  out.PutInt("a/int", -1234567890123LL);
  out.PutDouble("a/double", 0.1);
  out.PutDoubles("a/nan", std::vector<double>{std::numeric_limits<double>::quiet_NaN(), -0.0});
  nn::Matrix<float> m(2, 3);
  m << 1, 2, 3, 4, 5, 6.5f;
  out.PutMatrix("m", m);
  out.PutString("s", "hello\nworld");
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "mem");
  EXPECT_EQ(in.GetInt("a/int"), -1234567890123LL);
  EXPECT_EQ(in.GetDouble("a/double"), 0.1);
  std::vector<double> d(2);
  in.GetDoubles("a/nan", d);
  EXPECT_TRUE(std::isnan(d[0]));
  EXPECT_TRUE(std::signbit(d[1]));
  nn::Matrix<float> back;
  in.GetMatrix("m", back);
  EXPECT_EQ(back, m);
  EXPECT_EQ(in.GetString("s"), "hello\nworld");
  nn::Matrix<float> wrong(3, 2);
  EXPECT_THROW(in.GetMatrix("m", wrong), CheckpointError);
  EXPECT_THROW(in.GetInt("missing"), CheckpointError);
}

TEST(ArchiveTest, EveryFlippedByteIsDetected) {
  ArchiveWriter out;
  out.PutDoubles("x", std::vector<double>{1, 2, 3});
  out.PutString("y", "abc");
  const std::string bytes = out.Bytes();
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    std::string bad = bytes;
    bad[k] = static_cast<char>(bad[k] ^ 0x04);
    EXPECT_THROW(ArchiveReader::Parse(bad, "mem"), CheckpointError) << "byte " << k;
  }
  EXPECT_THROW(ArchiveReader::Parse(bytes.substr(0, bytes.size() - 1), "mem"), CheckpointError);
}

TEST(ArchiveTest, SaveIsAtomicAndLoadNamesTheFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rlnav_archive_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ArchiveWriter out;
  out.PutInt("k", 5);
  out.Save(dir / "a.rlckpt");
  EXPECT_EQ(ArchiveReader::Load(dir / "a.rlckpt").GetInt("k"), 5);
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir))
    ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
  try {
    ArchiveReader::Load(dir / "missing.rlckpt");
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.rlckpt"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

// A policy file is an archive too (Agent::SavePolicy): one whose sizes were corrupted behind a
// valid checksum (what fuzz/policy_fuzz found: a layer's own std::invalid_argument escaped) is a
// CheckpointError naming the file and the key, before anything is allocated.
TEST(ArchiveTest, APolicyWithCorruptedSizesIsACheckpointErrorNamingTheKey) {
  AgentConfigs configs;
  configs.td3.hidden = {8};
  std::mt19937_64 rng(1);
  const auto agent = MakeAgent("td3", 6, 2, configs, rng);
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) /
                                     ("rlnav_sizes_" + std::to_string(::getpid()) + ".policy");
  const auto write = [&](std::int64_t observation_dim, std::vector<double> hidden) {
    ArchiveWriter out;
    out.PutString("kind", "rlnav-policy");
    out.PutString("algorithm", "td3");
    out.PutInt("observation_dim", observation_dim);
    out.PutInt("action_dim", 2);
    out.PutDoubles("hidden", hidden);
    out.PutParameters("actor", std::as_const(*agent).actor().parameters());
    out.Save(path);
  };
  write(6, {8});
  EXPECT_EQ(LoadPolicy(path)->network().input_size(), 6);  // the file as SavePolicy writes it
  const auto message = [&] {
    try {
      LoadPolicy(path);
    } catch (const CheckpointError& e) {
      return std::string(e.what());
    }
    return std::string("no CheckpointError");
  };
  write(6, {1e300});
  EXPECT_EQ(message(),
            path.string() + ": hidden[0]: expected an integer from 1 to 1048576, got 1e+300");
  write(6, {std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(message(),
            path.string() + ": hidden[0]: expected an integer from 1 to 1048576, got nan");
  write(6, {8.5});
  EXPECT_EQ(message(),
            path.string() + ": hidden[0]: expected an integer from 1 to 1048576, got 8.5");
  write(-3, {8});
  EXPECT_EQ(message(),
            path.string() + ": observation_dim: expected an integer from 1 to 1048576, got -3");
  // Within the bounds but more parameters than the file holds: refused before allocating.
  write(1000000, {1000000});
  EXPECT_NE(message().find(": observation_dim, hidden, action_dim: expected sizes whose "),
            std::string::npos)
      << message();
  // Sizes that fit the file but not the stored parameters: the archive's shape check.
  write(7, {8});
  EXPECT_NE(message().find(path.string()), std::string::npos) << message();
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rlnav::agents
