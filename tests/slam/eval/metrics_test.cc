// Statistics, RPE pair selection (frames and metres) and the relative error, hand-computed.
#include "slam/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/util/error.h"

namespace abslam::eval {
namespace {

Rigid3d At(double x, double y = 0.0, double z = 0.0, double yaw_deg = 0.0) {
  return Rigid3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(x, y, z));
}

TEST(Stats, EvenCountHandComputed) {
  const ErrorStats s = ComputeStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std, not sqrt(5/3)
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
}

TEST(Stats, OddCountAndEmpty) {
  const ErrorStats s = ComputeStats({3.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.0 / 3.0));
  EXPECT_EQ(ComputeStats({}).count, 0u);
}

TEST(RpePairs, FramesAreNonOverlappingWindows) {
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 8; ++i) poses.push_back(At(i));
  const auto p3 = SelectRpePairs(poses, 3, DeltaUnit::kFrames);
  ASSERT_EQ(p3.size(), 2u);  // starts 0, 3, 6
  EXPECT_EQ(p3[0], std::make_pair(size_t{0}, size_t{3}));
  EXPECT_EQ(p3[1], std::make_pair(size_t{3}, size_t{6}));
  const auto p1 = SelectRpePairs(poses, 1, DeltaUnit::kFrames);
  ASSERT_EQ(p1.size(), 7u);
  EXPECT_EQ(p1[6], std::make_pair(size_t{6}, size_t{7}));
  EXPECT_THROW(SelectRpePairs(poses, 1.5, DeltaUnit::kFrames), InputError);
  EXPECT_THROW(SelectRpePairs(poses, 0, DeltaUnit::kFrames), InputError);
}

TEST(RpePairs, MetresAccumulateResetAndDropOvershoot) {
  // Steps of 0.5 m: the sum reaches exactly 1.0 at 2, 4, 6 (>= includes equality).
  std::vector<Rigid3d> half;
  for (int i = 0; i < 7; ++i) half.push_back(At(0.5 * i));
  const auto a = SelectRpePairs(half, 1.0, DeltaUnit::kMetres);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0], std::make_pair(size_t{2}, size_t{4}));
  EXPECT_EQ(a[1], std::make_pair(size_t{4}, size_t{6}));
  // Steps of 0.75 m: 1.5 at 2 (record, overshoot 0.5 dropped), 1.5 again at 4; a carried
  // overshoot would record 3 instead.
  std::vector<Rigid3d> three_quarter;
  for (int i = 0; i < 6; ++i) three_quarter.push_back(At(0.75 * i));
  const auto b = SelectRpePairs(three_quarter, 1.0, DeltaUnit::kMetres);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0], std::make_pair(size_t{2}, size_t{4}));
  // Uneven path in 2D: steps 3-4-5 triangle legs.
  const std::vector<Rigid3d> tri = {At(0, 0), At(3, 0), At(3, 4), At(0, 0), At(0, 1)};
  const auto c = SelectRpePairs(tri, 4.0, DeltaUnit::kMetres);  // sums 3, 7 -> rec 2; 5 -> rec 3; 1
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0], std::make_pair(size_t{2}, size_t{3}));
  EXPECT_THROW(SelectRpePairs(tri, -1.0, DeltaUnit::kMetres), InputError);
}

TEST(RelativePoseError, EvalMdExampleDiffersFromTumScript) {
  // evo and the TUM script differ under rotation error (docs/evaluation.md): GT I at x = 0, 1, 2;
  // estimate I at 0, Rz(90) at (1, .5, 0) and (1, 2, 0).
  const std::vector<Rigid3d> gt = {At(0), At(1), At(2)};
  const std::vector<Rigid3d> est = {At(0), At(1, 0.5, 0, 90), At(1, 2, 0, 90)};
  const Rigid3d e01 = RelativePoseError(gt[0], gt[1], est[0], est[1]);
  const Rigid3d e12 = RelativePoseError(gt[1], gt[2], est[1], est[2]);
  EXPECT_NEAR(e01.translation.norm(), 0.5, 1e-15);
  EXPECT_NEAR(e12.translation.norm(), 0.5, 1e-15);  // TUM's script gives 1.118 here
  EXPECT_NEAR(RotationAngleRad(e01.rotation) * 180.0 / M_PI, 90.0, 1e-12);
  EXPECT_NEAR(RotationAngleRad(e12.rotation) * 180.0 / M_PI, 0.0, 1e-12);
}

TEST(RotationAngle, AccurateForSmallAndLargeAngles) {
  for (double a : {1e-9, 1e-6, 0.1, 1.0, 3.0, M_PI}) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(a, Eigen::Vector3d(1, 2, 3).normalized()));
    EXPECT_NEAR(RotationAngleRad(q), a, 1e-15 + 1e-12 * a) << a;
    EXPECT_NEAR(RotationAngleRad(Eigen::Quaterniond(-q.coeffs())), a, 1e-15 + 1e-12 * a);
  }
}

}  // namespace
}  // namespace abslam::eval
