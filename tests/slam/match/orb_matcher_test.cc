// ORB matcher on synthetic frames with known truth: the motion-model projection search and the
// search for triangulation (epipolar check) must pair exactly the projections of the same point.
#include <gtest/gtest.h>

#include <random>

#include "slam/map/map.h"
#include "slam/match/orb_matcher.h"

namespace abslam {
namespace {

struct Scene {
  PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90);
  std::vector<Eigen::Vector3d> points;
  std::vector<cv::Mat> desc;
};

Scene MakeScene(int n) {
  Scene s;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-6, 6), z(4, 20);
  for (int i = 0; i < n; ++i) {
    s.points.emplace_back(u(rng), u(rng) * 0.6, z(rng));
    cv::Mat d(1, 32, CV_8U);
    for (int b = 0; b < 32; ++b) d.at<uint8_t>(b) = static_cast<uint8_t>(rng());
    s.desc.push_back(d);
  }
  return s;
}

// Keypoints at the projections; index i of the frame = index into `visible`.
Frame Observe(const Scene& s, const Rigid3d& cam_from_world, EntityId id,
              std::vector<int>* visible) {
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  visible->clear();
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d pc = cam_from_world * s.points[i];
    if (pc.z() <= 0) continue;
    const Eigen::Vector2d uv = s.cam.ProjectUnchecked(pc);
    if (!s.cam.InImage(uv, 10)) continue;
    kps.emplace_back(cv::Point2f(uv.x(), uv.y()), 31.f, 0.f, 1.f, 0);
    desc.push_back(s.desc[i]);
    visible->push_back(static_cast<int>(i));
  }
  Frame f(id, 0, kps, desc, s.cam, ScalePyramid::Make(8, 1.2), ImageBounds::Of(s.cam));
  f.cam_from_world = cam_from_world;
  return f;
}

TEST(OrbMatcher, MotionModelProjectionFindsTheSamePoints) {
  const Scene s = MakeScene(800);
  Map map(0);
  std::vector<int> vis_last, vis_cur;
  Frame last = Observe(s, Rigid3d(), 1, &vis_last);
  KeyFrame* kf = map.CreateKeyFrame(last);
  std::vector<MapPoint*> by_point(s.points.size(), nullptr);
  for (int i = 0; i < last.N(); ++i) {
    MapPoint* p = map.CreateMapPoint(s.points[vis_last[i]], kf);
    p->AddObservation(kf, i);
    kf->SetMapPoint(i, p);
    p->ComputeDistinctiveDescriptor();
    p->UpdateNormalAndDepth();
    last.map_points[i] = p;
    by_point[vis_last[i]] = p;
  }
  const Rigid3d truth(Eigen::Matrix3d(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY())),
                      Eigen::Vector3d(0.05, 0, -0.3));
  Frame cur = Observe(s, truth, 2, &vis_cur);
  // A prediction off by a few pixels, as a constant-velocity guess would be.
  cur.cam_from_world = Rigid3d(Eigen::Matrix3d(Eigen::AngleAxisd(0.025, Eigen::Vector3d::UnitY())),
                               truth.translation);
  const int n = OrbMatcher(0.9, true).SearchByProjection(&cur, last, 15);
  int correct = 0, wrong = 0;
  for (int j = 0; j < cur.N(); ++j) {
    if (!cur.map_points[j]) continue;
    (cur.map_points[j] == by_point[vis_cur[j]]) ? ++correct : ++wrong;
  }
  EXPECT_EQ(n, correct + wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(correct, 0.9 * std::min<int>(last.N(), cur.N()) - 40);
}

TEST(OrbMatcher, SearchForTriangulationRespectsEpipolarGeometry) {
  const Scene s = MakeScene(600);
  Map map(0);
  std::vector<int> vis1, vis2;
  const Rigid3d pose2(Eigen::Matrix3d(Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitY())),
                      Eigen::Vector3d(-0.8, 0, 0));
  KeyFrame* kf1 = map.CreateKeyFrame(Observe(s, Rigid3d(), 1, &vis1));
  KeyFrame* kf2 = map.CreateKeyFrame(Observe(s, pose2, 2, &vis2));
  // F12 from the poses: x1^T F12 x2 = 0.
  const Rigid3d c1_from_c2 = kf1->cam_from_world() * kf2->world_from_cam();
  const Eigen::Vector3d t = c1_from_c2.translation;
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d kinv = s.cam.K().inverse();
  const Eigen::Matrix3d f12 = kinv.transpose() * tx * c1_from_c2.RotationMatrix() * kinv;
  std::vector<std::pair<int, int>> matches;
  OrbMatcher(0.6, false).SearchForTriangulation(kf1, kf2, f12, &matches);
  int correct = 0;
  for (const auto& [i1, i2] : matches) correct += vis1[i1] == vis2[i2] ? 1 : 0;
  EXPECT_EQ(correct, static_cast<int>(matches.size()));
  EXPECT_GT(correct, 200);
}

}  // namespace
}  // namespace abslam
