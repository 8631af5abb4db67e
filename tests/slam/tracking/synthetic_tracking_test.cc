// Component test without rendering (docs/architecture.md, the test layers): tracking and mapping
// fed synthetic keypoints, i.e. exact projections (plus small noise) of known 3D points with stable
// per-point descriptors, along a known forward trajectory. The recovered trajectory, aligned by
// sim3, must match the truth closely, and every frame after init must track.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/eval/alignment.h"
#include "slam/mapping/local_mapper.h"
#include "slam/tracking/tracker.h"
#include "synthetic_world.h"

namespace abslam {
namespace {

using namespace testing_world;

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
