#include "rlnav/env/nearest_rows_encoder.h"

#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

// Row r of the matrix is [r, 10 r, 100 r]: the nearest (last) row is the largest.
EdgeMatrix Rows(int n) {
  EdgeMatrix edges(n, 3);
  for (int r = 0; r < n; ++r)
    edges.row(r) << r, 10.0 * r, 100.0 * r;
  return edges;
}

TEST(NearestRowsEncoder, TakesTheNearestRowsNearestFirstScaled) {
  const NearestRowsEncoder encoder(4, 2, 2.0);
  EXPECT_EQ(encoder.latent_dim(), 6);
  EXPECT_EQ(encoder.input_rows(), 4);
  Eigen::VectorXd z(6);
  encoder.Encode(Rows(4), z);
  // Row 3 (nearest), then row 2, each halved.
  Eigen::VectorXd expected(6);
  expected << 1.5, 15.0, 150.0, 1.0, 10.0, 100.0;
  EXPECT_EQ(z, expected);
}

TEST(NearestRowsEncoder, DefaultsAreTenRowsInFiveOutTenMetres) {
  const NearestRowsEncoder encoder;
  EXPECT_EQ(encoder.input_rows(), 10);
  EXPECT_EQ(encoder.latent_dim(), 15);
  Eigen::VectorXd z(15);
  encoder.Encode(Rows(10), z);
  EXPECT_EQ(z[0], 0.9);    // row 9 / 10 m
  EXPECT_EQ(z[14], 50.0);  // row 5's d / 10 m
}

TEST(NearestRowsEncoder, WritesIntoABlockOfALargerMatrix) {
  const NearestRowsEncoder encoder(3, 1, 1.0);
  Eigen::Matrix<double, 3, 2> out = Eigen::Matrix<double, 3, 2>::Zero();
  encoder.Encode(Rows(3), out.col(1));
  EXPECT_EQ(out.col(1), Eigen::Vector3d(2.0, 20.0, 200.0));
  EXPECT_EQ(out.col(0), Eigen::Vector3d::Zero());
}

TEST(NearestRowsEncoder, RejectsBadSizesNamingThem) {
  EXPECT_THROW(NearestRowsEncoder(3, 0), std::invalid_argument);
  try {
    NearestRowsEncoder(3, 4);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "NearestRowsEncoder: rows: expected 1 <= rows <= input_rows (3), got 4");
  }
  EXPECT_THROW(NearestRowsEncoder(3, 1, 0.0), std::invalid_argument);
  EXPECT_THROW(NearestRowsEncoder(3, 1, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  try {
    NearestRowsEncoder(3, 1, -2.0);
    FAIL() << "a negative scale was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "NearestRowsEncoder: scale: expected a finite value > 0, got -2.000000");
  }
  const NearestRowsEncoder encoder(3, 1);
  Eigen::VectorXd z(3);
  EXPECT_THROW(encoder.Encode(Rows(4), z), std::invalid_argument);
  Eigen::VectorXd short_z(2);
  EXPECT_THROW(encoder.Encode(Rows(3), short_z), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav
