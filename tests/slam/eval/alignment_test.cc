// Association (evo's rules) and Umeyama recovery of exact similarity transforms.
#include "slam/eval/alignment.h"

#include <gtest/gtest.h>

#include "slam/util/error.h"
#include "tests/slam/eval/test_util.h"

namespace abslam::eval {
namespace {

TEST(Association, TieGoesToEarliestStamp) {
  // 1.5 is exactly halfway between 1.0 and 2.0 (exact in binary).
  const Association a = AssociateByTimestamp({1.0, 2.0, 3.0, 4.0}, {1.5, 3.0}, 0.5);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.gt_index[0], 0u);
  EXPECT_EQ(a.est_index[0], 0u);
  EXPECT_EQ(a.gt_index[1], 2u);
  EXPECT_EQ(a.est_index[1], 1u);
}

TEST(Association, BoundaryIncludedAndBeyondExcluded) {
  // |dt| = 0.25 exactly (representable) is kept; 0.25 + 2^-20 is not.
  const Association a = AssociateByTimestamp({1.0, 2.0, 3.0}, {1.25, 2.0 + 0.25 + 0x1p-20}, 0.25);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a.gt_index[0], 0u);
  EXPECT_EQ(a.est_index[0], 0u);
}

TEST(Association, NotOneToOne) {
  // Two estimate stamps pick the same GT stamp.
  const Association a = AssociateByTimestamp({0.0, 1.0, 2.0, 3.0, 4.0}, {1.0, 1.125, 4.0}, 0.25);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.gt_index[0], 1u);
  EXPECT_EQ(a.gt_index[1], 1u);
  EXPECT_EQ(a.gt_index[2], 4u);
  EXPECT_EQ(a.est_index[1], 1u);
}

TEST(Association, WalksTheShorterListEstimateOnEqualLength) {
  const std::vector<double> gt = {0.0, 1.0, 1.5}, est = {0.0, 1.25, 5.0};
  // Equal length: walk the estimate. 0 -> 0, 1.25 -> gt 1.0 (tie with 1.5: earliest), 5 -> none.
  Association a = AssociateByTimestamp(gt, est, 0.5);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.gt_index[1], 1u);
  EXPECT_EQ(a.est_index[1], 1u);
  // GT shorter: walk GT; 1.0 and 1.5 both pick est 1.25.
  a = AssociateByTimestamp(gt, {0.0, 1.25, 5.0, 6.0}, 0.5);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.gt_index[2], 2u);
  EXPECT_EQ(a.est_index[2], 1u);
  EXPECT_EQ(a.est_index[1], 1u);
}

TEST(Association, OffsetIsAddedToEstimateStamps) {
  // Estimate clock 10 s behind: offset +10 aligns it, whichever list is longer.
  Association a = AssociateByTimestamp({10.0, 11.0, 12.0}, {0.0, 1.0, 2.0}, 0.01, 10.0);
  EXPECT_EQ(a.size(), 3u);
  a = AssociateByTimestamp({10.0, 11.0}, {0.0, 1.0, 2.0}, 0.01, 10.0);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.est_index[1], 1u);
  EXPECT_EQ(AssociateByTimestamp({10.0, 11.0}, {0.0, 1.0, 2.0}, 0.01).size(), 0u);
}

TEST(Association, EmptyAndNoOverlap) {
  EXPECT_EQ(AssociateByTimestamp({}, {1.0}, 0.01).size(), 0u);
  EXPECT_EQ(AssociateByTimestamp({1.0, 2.0}, {10.0, 11.0}, 0.01).size(), 0u);
}

TEST(Umeyama, RecoversRandomSim3Exactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Sim3d truth = testing::RandomSim3(rng);
    std::vector<Eigen::Vector3d> src, dst;
    for (int i = 0; i < 20; ++i) {
      src.emplace_back(u(rng), u(rng), u(rng));
      dst.push_back(truth * src.back());
    }
    const UmeyamaResult r = UmeyamaAlign(src, dst, true);
    EXPECT_FALSE(r.degenerate);
    EXPECT_NEAR(r.target_from_source.scale, truth.scale, 1e-12 * truth.scale);
    EXPECT_LT(r.target_from_source.rotation.angularDistance(truth.rotation), 1e-10);
    EXPECT_LT((r.target_from_source.translation - truth.translation).norm(), 1e-9);
    const UmeyamaResult se3 = UmeyamaAlign(src, dst, false);
    EXPECT_EQ(se3.target_from_source.scale, 1.0);
    EXPECT_LT(se3.target_from_source.rotation.angularDistance(truth.rotation), 1e-10);
  }
}

TEST(Umeyama, ScaleConventionMapsEstimateOntoGroundTruth) {
  // Estimate at half the GT size: the estimate must be scaled by 2.
  std::vector<Eigen::Vector3d> gt = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 1}}, est;
  for (const auto& p : gt) est.push_back(0.5 * p);
  const UmeyamaResult r = UmeyamaAlign(est, gt, true);
  EXPECT_NEAR(r.target_from_source.scale, 2.0, 1e-14);
}

TEST(Umeyama, ReflectionIsNotReturned) {
  // Mirror image: the best proper rotation, det +1.
  std::vector<Eigen::Vector3d> src = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, dst;
  for (const auto& p : src) dst.emplace_back(p.x(), p.y(), -p.z());
  const UmeyamaResult r = UmeyamaAlign(src, dst, true);
  EXPECT_NEAR(r.target_from_source.rotation.toRotationMatrix().determinant(), 1.0, 1e-12);
}

TEST(Umeyama, CollinearIsFlaggedDegenerate) {
  std::vector<Eigen::Vector3d> src = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, dst = src;
  EXPECT_TRUE(UmeyamaAlign(src, dst, true).degenerate);
  std::vector<Eigen::Vector3d> same = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  EXPECT_THROW(UmeyamaAlign(same, dst, true), InputError);
}

TEST(AlignMode, ParseAndName) {
  EXPECT_EQ(*ParseAlignMode("sim3"), AlignMode::kSim3);
  EXPECT_EQ(*ParseAlignMode("se3"), AlignMode::kSe3);
  EXPECT_EQ(*ParseAlignMode("none"), AlignMode::kNone);
  EXPECT_FALSE(ParseAlignMode("Sim3").has_value());
  EXPECT_STREQ(AlignModeName(AlignMode::kSe3), "se3");
}

}  // namespace
}  // namespace abslam::eval
