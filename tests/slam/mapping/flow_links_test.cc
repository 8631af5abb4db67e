// Triangulation from KLT links (Flow.triangulate, AB mode): two keyframes whose descriptors of the
// new points have blurred apart beyond TH_LOW give the epipolar ORB search nothing; the links
// tracking hands over give exactly the true points, and a link between two different points is
// refused by the reprojection check.
#include <gtest/gtest.h>

#include <random>

#include "slam/map/map.h"
#include "slam/mapping/local_mapper.h"
#include "tests/slam/mapping/mapping_test_util.h"

namespace abslam {
namespace {

using mapping_test::Flip;
using mapping_test::kCam;
using mapping_test::RandomDescriptor;

// A keyframe at `cam_from_world` whose keypoint i sees points[i].
KeyFrame* MakeKeyFrame(Map* map, EntityId id, const Rigid3d& cam_from_world,
                       const std::vector<Eigen::Vector3d>& points, const cv::Mat& descriptors) {
  std::vector<Eigen::Vector2d> uv;
  for (const Eigen::Vector3d& p : points) uv.push_back(kCam.ProjectUnchecked(cam_from_world * p));
  return mapping_test::MakeKeyFrame(map, id, cam_from_world, uv, descriptors);
}

constexpr int kShared = 30;  // points already in the map, seen by both keyframes
constexpr int kNew = 120;    // points seen by both, not yet triangulated

struct Scene {
  Map map{0};
  KeyFrame* kf1 = nullptr;
  KeyFrame* kf2 = nullptr;
  std::vector<Eigen::Vector3d> points;  // keypoint i of both keyframes sees points[i]
};

// kf1 at the origin, kf2 1.5 m to the right and 0.5 m ahead, both looking along +z; points at
// 5-25 m. The new points' descriptors differ by 70 bits between the two keyframes (> TH_LOW).
void MakeScene(Scene* s) {
  std::mt19937 rng(11);
  const Rigid3d pose2(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1.5, 0, -0.5));
  std::uniform_real_distribution<double> ux(-6, 6), uz(5, 25);
  cv::Mat desc1, desc2;
  while (static_cast<int>(s->points.size()) < kShared + kNew) {
    const Eigen::Vector3d p(ux(rng), 0.5 * ux(rng), uz(rng));
    if (!kCam.InImage(kCam.ProjectUnchecked(p), 20) ||
        !kCam.InImage(kCam.ProjectUnchecked(pose2 * p), 20)) {
      continue;
    }
    const cv::Mat d = RandomDescriptor(&rng);
    desc1.push_back(d);
    desc2.push_back(static_cast<int>(s->points.size()) < kShared ? d : Flip(d, 70));
    s->points.push_back(p);
  }
  s->kf1 = MakeKeyFrame(&s->map, 1, Rigid3d(), s->points, desc1);
  s->kf2 = MakeKeyFrame(&s->map, 2, pose2, s->points, desc2);
  for (int i = 0; i < kShared; ++i) {
    MapPoint* p = s->map.CreateMapPoint(s->points[i], s->kf1);
    p->AddObservation(s->kf1, i);
    s->kf1->SetMapPoint(i, p);
    p->ComputeDistinctiveDescriptor();
    p->UpdateNormalAndDepth();
    s->kf2->SetMapPoint(i, p);  // as tracking leaves it: matched, observation added by mapping
  }
  s->kf1->UpdateConnections();
}

int NewPointsIn(const KeyFrame* kf) {
  int n = 0;
  for (int i = kShared; i < kf->N(); ++i) n += kf->MapPointAt(i) ? 1 : 0;
  return n;
}

TEST(FlowLinks, BlurredDescriptorsLeaveTheOrbSearchNothing) {
  Scene s;
  MakeScene(&s);
  LocalMapper mapper;
  const MappingStats stats = mapper.ProcessKeyFrame(s.kf2);
  EXPECT_EQ(stats.new_points, 0);
  EXPECT_EQ(NewPointsIn(s.kf2), 0);
}

TEST(FlowLinks, LinksTriangulateTheTruePointsAndRefuseAWrongOne) {
  Scene s;
  MakeScene(&s);
  // Two of the new points, the farthest apart in kf2's image, are linked crosswise; the others
  // are linked truly.
  int a = kShared, b = kShared + 1;
  float best = -1.f;
  for (int i = kShared; i < kShared + kNew; ++i) {
    for (int j = i + 1; j < kShared + kNew; ++j) {
      const cv::Point2f d = s.kf2->keypoints[i].pt - s.kf2->keypoints[j].pt;
      if (d.dot(d) > best) {
        best = d.dot(d);
        a = i;
        b = j;
      }
    }
  }
  ASSERT_GT(best, 100.0f * 100.0f);
  for (int i = kShared; i < kShared + kNew; ++i) {
    if (i != a && i != b) s.kf2->flow_links.emplace_back(i, i);
  }
  s.kf2->flow_links.emplace_back(a, b);
  s.kf2->flow_links.emplace_back(b, a);
  s.kf2->flow_link_kf = s.kf1;
  LocalMapper mapper;
  mapper.ProcessKeyFrame(s.kf2);
  EXPECT_EQ(NewPointsIn(s.kf2), kNew - 2);
  for (int i = kShared; i < kShared + kNew; ++i) {
    if (i == a || i == b) continue;
    const MapPoint* p = s.kf2->MapPointAt(i);
    ASSERT_NE(p, nullptr) << i;
    EXPECT_EQ(s.kf1->MapPointAt(i), p);
    // Keypoints are floats: 1e-5 px of rounding at 5-25 m.
    EXPECT_LT((p->position() - s.points[i]).norm(), 1e-5 * s.points[i].norm()) << i;
  }
  EXPECT_EQ(s.kf2->MapPointAt(a), nullptr);
  EXPECT_EQ(s.kf2->MapPointAt(b), nullptr);
}

}  // namespace
}  // namespace abslam
