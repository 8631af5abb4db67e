// Component test without rendering (DESIGN.md section 4, layer 3): tracking and mapping fed
// synthetic keypoints, i.e. exact projections (plus small noise) of known 3D points with
// stable per-point descriptors, along a known forward trajectory. The recovered trajectory,
// aligned by sim3, must match the truth closely, and every frame after init must track.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/eval/alignment.h"
#include "slam/mapping/local_mapper.h"
#include "slam/tracking/tracker.h"

namespace abslam {
namespace {

struct World {
  PinholeCamera camera;
  std::vector<Eigen::Vector3d> points;
  std::vector<cv::Mat> descriptors;
};

World MakeWorld(uint32_t seed) {
  World w;
  w.camera = PinholeCamera::FromHfov(640, 480, 90.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-12.0, 12.0), uy(-4.0, 3.0), uz(-5.0, 60.0);
  for (int i = 0; i < 6000; ++i) {
    Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    if (std::abs(p.x()) < 2.0) p.x() += p.x() < 0 ? -2.0 : 2.0;  // keep the corridor free
    w.points.push_back(p);
    cv::Mat d(1, 32, CV_8U);
    for (int b = 0; b < 32; ++b) d.at<uint8_t>(b) = static_cast<uint8_t>(rng() & 0xff);
    w.descriptors.push_back(d);
  }
  return w;
}

// Camera (optical frame: x right, y down, z forward) moving along z with a gentle yaw.
Rigid3d CamFromWorldAt(int k) {
  const double yaw = 0.004 * k;
  const Eigen::Matrix3d r_wc = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d c(0.6 * std::sin(0.05 * k), 0.0, 0.25 * k);
  return Rigid3d(r_wc, c).Inverse();
}

void Observe(const World& w, const Rigid3d& cam_from_world, std::mt19937* rng,
             std::vector<cv::KeyPoint>* kps, cv::Mat* desc) {
  std::normal_distribution<double> noise(0.0, 0.3);
  kps->clear();
  *desc = cv::Mat();
  for (size_t i = 0; i < w.points.size(); ++i) {
    const Eigen::Vector3d pc = cam_from_world * w.points[i];
    if (pc.z() < 0.5 || pc.z() > 80) continue;
    const Eigen::Vector2d uv =
        w.camera.ProjectUnchecked(pc) + Eigen::Vector2d(noise(*rng), noise(*rng));
    if (!w.camera.InImage(uv, 20)) continue;
    // Closer points look bigger: detected at coarser pyramid levels.
    const int octave =
        std::clamp(static_cast<int>(std::floor(std::log(30.0 / pc.norm()) / std::log(1.2))), 0, 7);
    kps->emplace_back(cv::Point2f(uv.x(), uv.y()), 31.f, 0.f, 1.f, octave);
    desc->push_back(w.descriptors[i]);
  }
}

TEST(SyntheticTracking, RecoversTrajectoryFromProjectedPoints) {
  const World w = MakeWorld(7);
  Atlas atlas;
  TrackingOptions options;
  options.flow_enabled = false;
  options.fps = 10;
  Tracker tracker(
      options, w.camera, &atlas, [] { return true; }, [] {});
  LocalMapper mapper;
  std::mt19937 rng(3);
  const int n_frames = 60;
  int tracked = 0;
  for (int k = 0; k < n_frames; ++k) {
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    Observe(w, CamFromWorldAt(k), &rng, &kps, &desc);
    const TrackOutput out = tracker.TrackKeypoints(kps, desc, int64_t(k) * 100000000);
    for (KeyFrame* kf : out.new_keyframes) mapper.ProcessKeyFrame(kf);
    tracked += (out.state == FrameOutcome::kOk) ? 1 : 0;
  }
  EXPECT_GE(tracked, n_frames - 5);
  ASSERT_EQ(atlas.maps().size(), 1u);

  // Rebuild poses from the records (as the system does) and align to the truth.
  std::vector<Eigen::Vector3d> est, gt;
  for (size_t i = 0; i < tracker.records().size(); ++i) {
    const FrameRecord& r = tracker.records()[i];
    if (!r.reference_kf) continue;
    Rigid3d cam_from_kf = r.cam_from_ref;
    KeyFrame* kf = r.reference_kf;
    while (kf->bad()) {
      cam_from_kf = cam_from_kf * kf->cam_from_parent();
      kf = kf->parent();
    }
    est.push_back((cam_from_kf * kf->cam_from_world()).Inverse().translation);
    gt.push_back(CamFromWorldAt(static_cast<int>(i)).Inverse().translation);
  }
  ASSERT_GE(est.size(), 50u);
  const Sim3d gt_from_est = eval::UmeyamaAlign(est, gt, true).target_from_source;
  double sq = 0.0;
  for (size_t i = 0; i < est.size(); ++i) sq += (gt_from_est * est[i] - gt[i]).squaredNorm();
  const double rmse = std::sqrt(sq / est.size());
  const double path = 0.25 * (n_frames - 1);
  std::printf("synthetic: %zu poses, ATE rmse %.4f m over %.1f m (%.3f %%)\n", est.size(), rmse,
              path, 100 * rmse / path);
  EXPECT_LT(rmse, 0.005 * path);
}

}  // namespace
}  // namespace abslam
