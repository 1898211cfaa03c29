#include "rlnav/agents/replay_buffer.h"

#include <random>

#include <gtest/gtest.h>

namespace rlnav::agents {
namespace {

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v)
    out[i++] = x;
  return out;
}

TEST(ReplayBufferTest, StoresTransitionsAsFloatAndOverwritesTheOldestWhenFull) {
  ReplayBuffer buffer(2, 1, 3);
  for (int k = 0; k < 5; ++k) {
    buffer.Add(Vec({double(k), 0.5}), Vec({-0.25 * k}), 10.0 + k, Vec({k + 1.0, 0.5}), k == 4);
  }
  EXPECT_EQ(buffer.size(), 3);
  Batch t;
  // The three newest remain, oldest first: k = 2, 3, 4.
  for (int i = 0; i < 3; ++i) {
    buffer.Get(i, &t);
    const int k = i + 2;
    EXPECT_EQ(t.observations(0, 0), float(k));
    EXPECT_EQ(t.actions(0, 0), float(-0.25 * k));
    EXPECT_EQ(t.rewards(0, 0), float(10 + k));
    EXPECT_EQ(t.next_observations(0, 0), float(k + 1));
    EXPECT_EQ(t.terminals(0, 0), k == 4 ? 1.0f : 0.0f);
  }
  EXPECT_THROW(buffer.Get(3, &t), std::out_of_range);
  EXPECT_THROW(buffer.Add(Vec({1.0}), Vec({0.0}), 0.0, Vec({1.0, 2.0}), false),
               std::invalid_argument);
}

TEST(ReplayBufferTest, SamplesConsistentRowsUniformly) {
  ReplayBuffer buffer(1, 1, 100);
  for (int k = 0; k < 10; ++k)
    buffer.Add(Vec({double(k)}), Vec({k / 10.0}), 2.0 * k, Vec({k + 0.5}), false);
  std::mt19937_64 rng(3);
  Batch batch;
  std::vector<int> counts(10, 0);
  for (int round = 0; round < 200; ++round) {
    buffer.Sample(50, rng, &batch);
    ASSERT_EQ(batch.size(), 50);
    for (int b = 0; b < 50; ++b) {
      const int k = static_cast<int>(batch.observations(0, b));
      // Every column is one stored transition, not a mix.
      EXPECT_EQ(batch.rewards(0, b), 2.0f * k);
      EXPECT_EQ(batch.next_observations(0, b), k + 0.5f);
      ++counts[static_cast<std::size_t>(k)];
    }
  }
  // 10000 draws over 10 slots: each about 1000 (binomial sd 30).
  for (int c : counts) {
    EXPECT_GT(c, 880);
    EXPECT_LT(c, 1120);
  }
}

TEST(ReplayBufferTest, SaveLoadRoundTripIsExact) {
  ReplayBuffer a(2, 2, 4);
  for (int k = 0; k < 6; ++k)
    a.Add(Vec({k * 0.1, -k * 0.3}), Vec({0.7, -0.1 * k}), k * 1.5, Vec({k * 0.2, 1.0}), k % 2);
  ArchiveWriter out;
  a.Save("replay", out);
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "mem");
  ReplayBuffer b(2, 2, 4);
  b.Load("replay", in);
  ASSERT_EQ(b.size(), a.size());
  Batch ta, tb;
  for (int i = 0; i < 4; ++i) {
    a.Get(i, &ta);
    b.Get(i, &tb);
    EXPECT_EQ(ta.observations, tb.observations);
    EXPECT_EQ(ta.actions, tb.actions);
    EXPECT_EQ(ta.rewards, tb.rewards);
    EXPECT_EQ(ta.terminals, tb.terminals);
  }
  // The next write goes to the same slot in both.
  a.Add(Vec({9, 9}), Vec({0, 0}), 9, Vec({9, 9}), false);
  b.Add(Vec({9, 9}), Vec({0, 0}), 9, Vec({9, 9}), false);
  a.Get(0, &ta);
  b.Get(0, &tb);
  EXPECT_EQ(ta.observations, tb.observations);
  ReplayBuffer wrong(3, 2, 4);
  EXPECT_THROW(wrong.Load("replay", in), ArchiveError);
}

TEST(ReplayBufferTest, AFullRingLoadedIntoALargerCapacityContinuesOldestFirst) {
  // Capacity 4 after 6 transitions holds 2, 3, 4, 5 with the next write at slot 2.
  ReplayBuffer a(1, 1, 4);
  for (int k = 0; k < 6; ++k)
    a.Add(Vec({k + 1.0}), Vec({0.0}), k + 1.0, Vec({0.0}), false);
  ArchiveWriter out;
  a.Save("replay", out);
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "mem");
  ReplayBuffer b(1, 1, 8);
  b.Load("replay", in);
  ASSERT_EQ(b.size(), 4);
  Batch t;
  for (int i = 0; i < 4; ++i) {
    b.Get(i, &t);
    EXPECT_EQ(t.rewards(0, 0), static_cast<float>(i + 3)) << i;
    EXPECT_EQ(t.observations(0, 0), static_cast<float>(i + 3)) << i;
  }
  // The next writes fill slots 4, 5, ...: every slot below size() holds a stored transition.
  for (int k = 6; k < 10; ++k)
    b.Add(Vec({k + 1.0}), Vec({0.0}), k + 1.0, Vec({0.0}), false);
  ASSERT_EQ(b.size(), 8);
  for (int i = 0; i < 8; ++i) {
    b.Get(i, &t);
    EXPECT_EQ(t.rewards(0, 0), static_cast<float>(i + 3)) << i;
  }
  // Into a smaller capacity it does not fit.
  ReplayBuffer small(1, 1, 3);
  EXPECT_THROW(small.Load("replay", in), ArchiveError);
}

}  // namespace
}  // namespace rlnav::agents
