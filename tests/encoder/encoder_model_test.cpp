// The trainable network's layout, input packing with normalisation, and the model file.
#include "rlnav/encoder/encoder_model.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/nn/serialization.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

class EncoderModelTest : public test::ScratchDirTest {
 protected:
  static std::string Bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
};

InputNormalization Normalization() {
  InputNormalization n;
  n.offset = Eigen::Vector3f(0.5f, -0.25f, 1.0f);
  n.scale = Eigen::Vector3f(0.1f, 0.2f, 0.5f);
  return n;
}

TEST_F(EncoderModelTest, LayoutIsTheSpecNetwork) {
  std::mt19937_64 rng(1);
  const EncoderClassifier c(rng, {});
  const nn::Sequential<float>& net = c.network();
  ASSERT_EQ(net.size(), 4);
  EXPECT_EQ(net.input_size(), 30);
  EXPECT_EQ(net.layer(0).kind(), "lstm");
  EXPECT_EQ(net.layer(0).output_size(), 32);
  EXPECT_EQ(net.layer(1).output_size(), 16);
  EXPECT_EQ(net.layer(2).kind(), "tanh");
  EXPECT_EQ(net.output_size(), 1);
  // 4*32*(3 + 32 + 1) LSTM + 16*33 latent + 17 head.
  EXPECT_EQ(net.parameter_count(), 4 * 32 * 36 + 16 * 33 + 17);
}

TEST_F(EncoderModelTest, PackInputsNormalisesInTheLstmLayout) {
  std::mt19937_64 rng(1);
  const EncoderClassifier c(rng, Normalization());
  CollisionDataset data;
  data.inputs.resize(2, 30);
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 30; ++k)
      data.inputs(i, k) = 100 * i + k;
  }
  data.labels = {0, 1};
  const std::vector<int> indices = {1, 0};
  nn::Matrix<float> x;
  c.PackInputs(data, indices, &x);
  ASSERT_EQ(x.rows(), 30);
  ASSERT_EQ(x.cols(), 2);
  // Column 0 is sample 1; row 3t+k is feature k of edge row t.
  EXPECT_FLOAT_EQ(x(0, 0), (100.0f - 0.5f) * 0.1f);
  EXPECT_FLOAT_EQ(x(1, 0), (101.0f + 0.25f) * 0.2f);
  EXPECT_FLOAT_EQ(x(29, 0), (129.0f - 1.0f) * 0.5f);
  EXPECT_FLOAT_EQ(x(3 * 4 + 2, 1), (14.0f - 1.0f) * 0.5f);
  data.rows = 9;
  EXPECT_THROW(c.PackInputs(data, indices, &x), std::invalid_argument);
}

TEST_F(EncoderModelTest, SaveLoadRoundTripKeepsEveryValueAndTheBytes) {
  std::mt19937_64 rng(2);
  const EncoderClassifier c(rng, Normalization());
  const fs::path a = dir_ / "a.rlnn";
  const fs::path b = dir_ / "b.rlnn";
  c.Save(a);
  const EncoderClassifier back = EncoderClassifier::Load(a);
  EXPECT_EQ(back.normalization().offset, c.normalization().offset);
  EXPECT_EQ(back.normalization().scale, c.normalization().scale);
  const auto p = c.network().parameters();
  const auto q = back.network().parameters();
  ASSERT_EQ(p.size(), q.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i]->name, q[i]->name);
    EXPECT_TRUE(p[i]->value == q[i]->value) << p[i]->name;
  }
  back.Save(b);
  EXPECT_EQ(Bytes(a), Bytes(b));
  // Tens of kB: 6 normalisation + 5201 network floats plus names and headers.
  EXPECT_GT(fs::file_size(a), 20000u);
  EXPECT_LT(fs::file_size(a), 22000u);
}

TEST_F(EncoderModelTest, LoadRejectsOtherAndDamagedFiles) {
  std::mt19937_64 rng(3);
  const EncoderClassifier c(rng, {});
  const fs::path good = dir_ / "good.rlnn";
  c.Save(good);
  std::string bytes = Bytes(good);
  bytes[bytes.size() / 2] ^= 0x5a;
  const fs::path damaged = dir_ / "damaged.rlnn";
  std::ofstream(damaged, std::ios::binary) << bytes;
  EXPECT_THROW(EncoderClassifier::Load(damaged), nn::SerializationError);
  // A plain network file (no normalisation records) is not a model file.
  const fs::path plain = dir_ / "plain.rlnn";
  nn::Save(c.network(), plain);
  EXPECT_THROW(EncoderClassifier::Load(plain), nn::SerializationError);
  EXPECT_THROW(EncoderClassifier::Load(dir_ / "missing.rlnn"), nn::SerializationError);
}

TEST_F(EncoderModelTest, RejectsZeroOrNonFiniteNormalisation) {
  std::mt19937_64 rng(4);
  InputNormalization bad;
  bad.scale(1) = 0.0f;
  EXPECT_THROW(EncoderClassifier(rng, bad), std::invalid_argument);
  bad = {};
  bad.offset(2) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(EncoderClassifier(rng, bad), std::invalid_argument);
  // A NaN weight written into a model file is refused on load.
  EncoderClassifier c(rng, {});
  c.network().parameters()[1]->value(3, 4) = std::numeric_limits<float>::quiet_NaN();
  const fs::path p = dir_ / "nan.rlnn";
  c.Save(p);
  EXPECT_THROW(EncoderClassifier::Load(p), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav
