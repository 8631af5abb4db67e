// The search for triangulation restricted to the epipolar segment of the depths and parallax a
// new point may have (slam/match/orb_matcher.h, TriangulationLimits): on a synthetic pair, the
// true match is found, and a look-alike on the same epipolar line but beyond the depth range (or
// with too little parallax) is not, while the unrestricted search takes the look-alike.
#include <gtest/gtest.h>

#include <random>

#include "slam/map/map.h"
#include "slam/match/orb_matcher.h"
#include "tests/slam/mapping/mapping_test_util.h"

namespace abslam {
namespace {

using mapping_test::Flip;
using mapping_test::kCam;
using mapping_test::MakeKeyFrame;
using mapping_test::RandomDescriptor;

Eigen::Matrix3d Fundamental(const KeyFrame* kf1, const KeyFrame* kf2) {
  const Rigid3d c1_from_c2 = kf1->cam_from_world() * kf2->world_from_cam();
  const Eigen::Vector3d t = c1_from_c2.translation;
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d kinv = kCam.K().inverse();
  return kinv.transpose() * tx * c1_from_c2.RotationMatrix() * kinv;
}

struct Pair {
  Map map{0};
  KeyFrame* kf1 = nullptr;
  KeyFrame* kf2 = nullptr;
  int true_index = -1, distractor_index = -1;
};

// kf1 at the origin sees a point at depth 10 m; kf2 is 1 m to the side. In kf2 the true match
// differs from kf1's descriptor by 12 bits; a look-alike (2 bits) sits on the same epipolar line
// where the ray has depth 100 m (parallax 0.57 degrees). Other points fill both images.
void MakePair(Pair* pair) {
  std::mt19937 rng(3);
  const Rigid3d pose2(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1.0, 0, 0));
  const Eigen::Vector3d x_true(0.5, 0.2, 10.0);
  const Eigen::Vector3d x_far = x_true * 10.0;  // same ray of kf1, depth 100
  std::vector<Eigen::Vector2d> uv1{kCam.ProjectUnchecked(x_true)};
  std::vector<Eigen::Vector2d> uv2{kCam.ProjectUnchecked(pose2 * x_true),
                                   kCam.ProjectUnchecked(pose2 * x_far)};
  const cv::Mat d = RandomDescriptor(&rng);
  cv::Mat desc1 = d.clone(), desc2 = Flip(d, 12);
  desc2.push_back(Flip(d, 2));
  std::uniform_real_distribution<double> ux(-4, 4), uz(6, 30);
  while (uv1.size() < 200) {
    const Eigen::Vector3d p(ux(rng), 0.6 * ux(rng), uz(rng));
    const Eigen::Vector2d a = kCam.ProjectUnchecked(p), b = kCam.ProjectUnchecked(pose2 * p);
    if (!kCam.InImage(a, 10) || !kCam.InImage(b, 10)) continue;
    uv1.push_back(a);
    uv2.push_back(b);
    const cv::Mat dp = RandomDescriptor(&rng);
    desc1.push_back(dp);
    desc2.push_back(dp);
  }
  pair->kf1 = MakeKeyFrame(&pair->map, 1, Rigid3d(), uv1, desc1);
  pair->kf2 = MakeKeyFrame(&pair->map, 2, pose2, uv2, desc2);
  pair->true_index = 0;
  pair->distractor_index = 1;
}

int MatchOf(const std::vector<std::pair<int, int>>& matches, int i1) {
  for (const auto& [a, b] : matches) {
    if (a == i1) return b;
  }
  return -1;
}

TEST(TriangulationSearch, UnrestrictedTakesTheLookAlike) {
  Pair p;
  MakePair(&p);
  std::vector<std::pair<int, int>> matches;
  OrbMatcher(0.6, false).SearchForTriangulation(p.kf1, p.kf2, Fundamental(p.kf1, p.kf2), &matches);
  EXPECT_EQ(MatchOf(matches, 0), p.distractor_index);
}

TEST(TriangulationSearch, DepthRangeExcludesTheLookAlike) {
  Pair p;
  MakePair(&p);
  TriangulationLimits limits;
  limits.min_depth = 3.0;
  limits.max_depth = 40.0;
  std::vector<std::pair<int, int>> matches;
  OrbMatcher(0.6, false)
      .SearchForTriangulation(p.kf1, p.kf2, Fundamental(p.kf1, p.kf2), limits, &matches);
  EXPECT_EQ(MatchOf(matches, 0), p.true_index);
  // The background points (identical descriptors, all within the range) are all matched right.
  int correct = 0;
  for (const auto& [i1, i2] : matches) correct += (i1 > 0 && i2 == i1 + 1) ? 1 : 0;
  EXPECT_EQ(correct + 1, static_cast<int>(matches.size()));
  EXPECT_GT(correct, 150);
}

TEST(TriangulationSearch, ParallaxLimitExcludesTheLookAlike) {
  Pair p;
  MakePair(&p);
  TriangulationLimits limits;  // no depth range: only the 1.15 degree parallax minimum
  limits.max_cos_parallax = 0.9998;
  std::vector<std::pair<int, int>> matches;
  OrbMatcher(0.6, false)
      .SearchForTriangulation(p.kf1, p.kf2, Fundamental(p.kf1, p.kf2), limits, &matches);
  EXPECT_EQ(MatchOf(matches, 0), p.true_index);
}

TEST(TriangulationSearch, PointBeyondTheRangeIsNotMatchedAtAll) {
  Pair p;
  MakePair(&p);
  TriangulationLimits limits;
  limits.min_depth = 20.0;  // the true point (10 m) is nearer, the look-alike (100 m) farther
  limits.max_depth = 60.0;
  std::vector<std::pair<int, int>> matches;
  OrbMatcher(0.6, false)
      .SearchForTriangulation(p.kf1, p.kf2, Fundamental(p.kf1, p.kf2), limits, &matches);
  EXPECT_EQ(MatchOf(matches, 0), -1);
}

// kf1's point has its true match (12 bits off) and a look-alike (17 bits off) on the same part of
// the epipolar segment, both inside the depth range. The ratio decides: 12 > 0.6 x 17 rejects
// both, 12 < 0.75 x 17 takes the true one.
TEST(TriangulationSearch, RatioDecidesBetweenTwoLookAlikesOnTheSegment) {
  std::mt19937 rng(5);
  Map map(0);
  const Rigid3d pose2(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1.0, 0, 0));
  const Eigen::Vector3d x_true(0.5, 0.2, 10.0);
  const Eigen::Vector3d x_alike = x_true * 1.5;  // same ray of kf1, depth 15 m
  const std::vector<Eigen::Vector2d> uv1{kCam.ProjectUnchecked(x_true)};
  const std::vector<Eigen::Vector2d> uv2{kCam.ProjectUnchecked(pose2 * x_true),
                                         kCam.ProjectUnchecked(pose2 * x_alike)};
  const cv::Mat d = RandomDescriptor(&rng);
  cv::Mat desc2 = Flip(d, 12);
  desc2.push_back(Flip(d, 17));
  KeyFrame* kf1 = MakeKeyFrame(&map, 1, Rigid3d(), uv1, d.clone());
  KeyFrame* kf2 = MakeKeyFrame(&map, 2, pose2, uv2, desc2);
  TriangulationLimits limits;
  limits.min_depth = 3.0;
  limits.max_depth = 40.0;
  std::vector<std::pair<int, int>> matches;
  OrbMatcher(0.6, false).SearchForTriangulation(kf1, kf2, Fundamental(kf1, kf2), limits, &matches);
  EXPECT_EQ(MatchOf(matches, 0), -1);
  OrbMatcher(0.75, false).SearchForTriangulation(kf1, kf2, Fundamental(kf1, kf2), limits, &matches);
  EXPECT_EQ(MatchOf(matches, 0), 0);
}

// A facade at 10 m in front of kf1: the keypoint to triangulate has four mapped neighbours on it
// (9.5-10.5 m, within 30 px) and a look-alike window 2 bits off on its epipolar line at 15 m,
// where the true match is 12 bits off. With no ratio test and the keyframe's depth range alone
// the look-alike wins; the neighbours' depth prior (x 1.2) leaves only the true match.
TEST(TriangulationSearch, NeighbourDepthPriorExcludesTheWindowOneFloorBack) {
  std::mt19937 rng(7);
  Map map(0);
  const Rigid3d pose2(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1.0, 0, 0));
  const Eigen::Vector3d x_true(0.5, 0.2, 10.0);
  const std::vector<Eigen::Vector3d> mapped{
      {0.9, 0.2, 9.5}, {0.1, 0.2, 10.5}, {0.5, 0.6, 10.0}, {0.5, -0.2, 10.2}};
  std::vector<Eigen::Vector2d> uv1{kCam.ProjectUnchecked(x_true)};
  std::vector<Eigen::Vector2d> uv2{kCam.ProjectUnchecked(pose2 * x_true),
                                   kCam.ProjectUnchecked(pose2 * (x_true * 1.5))};
  const cv::Mat d = RandomDescriptor(&rng);
  cv::Mat desc1 = d.clone(), desc2 = Flip(d, 12);
  desc2.push_back(Flip(d, 2));
  for (const Eigen::Vector3d& x : mapped) {
    uv1.push_back(kCam.ProjectUnchecked(x));
    desc1.push_back(RandomDescriptor(&rng));
  }
  KeyFrame* kf1 = MakeKeyFrame(&map, 1, Rigid3d(), uv1, desc1);
  KeyFrame* kf2 = MakeKeyFrame(&map, 2, pose2, uv2, desc2);
  for (size_t k = 0; k < mapped.size(); ++k) {
    MapPoint* p = map.CreateMapPoint(mapped[k], kf1);
    p->AddObservation(kf1, static_cast<int>(k) + 1);
    kf1->SetMapPoint(static_cast<int>(k) + 1, p);
  }
  TriangulationLimits limits;
  limits.min_depth = 3.0;
  limits.max_depth = 40.0;
  std::vector<std::pair<int, int>> matches;
  const OrbMatcher matcher(1.0, false);
  matcher.SearchForTriangulation(kf1, kf2, Fundamental(kf1, kf2), limits, &matches);
  EXPECT_EQ(MatchOf(matches, 0), 1);

  std::vector<std::optional<KeyFrame::DepthRange>> prior = kf1->NeighbourDepthRanges(30.0, 3);
  ASSERT_TRUE(prior[0].has_value());
  EXPECT_NEAR(prior[0]->min_depth, 9.5, 1e-9);
  EXPECT_NEAR(prior[0]->max_depth, 10.5, 1e-9);
  prior[0]->min_depth /= 1.2;
  prior[0]->max_depth *= 1.2;
  limits.keypoint_depth = &prior;
  matcher.SearchForTriangulation(kf1, kf2, Fundamental(kf1, kf2), limits, &matches);
  EXPECT_EQ(MatchOf(matches, 0), 0);
}

// NeighbourDepthRanges gives a range only to open keypoints with enough mapped neighbours in the
// window, and ignores points behind the camera and points marked bad.
TEST(TriangulationSearch, NeighbourDepthRangesNeedEnoughGoodNeighbours) {
  std::mt19937 rng(9);
  Map map(0);
  // 0: open, three mapped neighbours within 20 px (one is marked bad below); 4: open, alone; 5:
  // open, 70 px from the nearest of them.
  const std::vector<Eigen::Vector2d> uv{{300, 200}, {310, 200}, {300, 212},
                                        {290, 195}, {100, 400}, {380, 200}};
  cv::Mat desc;
  for (size_t k = 0; k < uv.size(); ++k) desc.push_back(RandomDescriptor(&rng));
  KeyFrame* kf = MakeKeyFrame(&map, 1, Rigid3d(), uv, desc);
  const double depths[] = {8.0, 12.0, 20.0};
  for (int k = 1; k <= 3; ++k) {
    const Eigen::Vector3d x = kCam.Unproject(uv[k]) * depths[k - 1];
    MapPoint* p = map.CreateMapPoint(x, kf);
    p->AddObservation(kf, k);
    kf->SetMapPoint(k, p);
  }
  std::vector<std::optional<KeyFrame::DepthRange>> r = kf->NeighbourDepthRanges(20.0, 3);
  ASSERT_EQ(r.size(), uv.size());
  ASSERT_TRUE(r[0].has_value());
  EXPECT_NEAR(r[0]->min_depth, 8.0, 1e-9);
  EXPECT_NEAR(r[0]->max_depth, 20.0, 1e-9);
  EXPECT_FALSE(r[1].has_value());  // has its own point
  EXPECT_FALSE(r[4].has_value());
  EXPECT_FALSE(r[5].has_value());
  kf->MapPointAt(3)->SetBadFlag();
  r = kf->NeighbourDepthRanges(20.0, 3);
  EXPECT_FALSE(r[0].has_value());
  r = kf->NeighbourDepthRanges(20.0, 2);
  ASSERT_TRUE(r[0].has_value());
  EXPECT_NEAR(r[0]->max_depth, 12.0, 1e-9);
}

}  // namespace
}  // namespace abslam
