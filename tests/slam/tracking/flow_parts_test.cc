// Unit tests of the flow parts of tracking on their own: the flow gate's decisions on scripted
// match counts, the lost-frame recovery's anchor (expiry, carried step, shift-turned
// prediction), and the flow seeds carried by KLT from one keyframe to the next on a textured
// image shifted by a known offset.
#include <gtest/gtest.h>

#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>

#include "slam/map/keyframe.h"
#include "slam/map/map.h"
#include "slam/match/flow_matcher.h"
#include "slam/tracking/flow_gate.h"
#include "slam/tracking/flow_seeds.h"
#include "slam/tracking/lost_frame_recovery.h"
#include "synthetic_world.h"

namespace abslam {
namespace {

using namespace testing_world;

FlowGate MakeGate() {
  FlowGateOptions options;
  options.min = 30;
  options.ratio = 0.5;
  options.calm_min = 100;
  return FlowGate(options, /*calm_frames=*/3);
}

TEST(FlowGate, HealthyNeedsTheMinimumAndNoSuddenDrop) {
  FlowGate gate = MakeGate();
  EXPECT_FALSE(gate.active());
  // No previous frame: only Flow.gateMin counts.
  EXPECT_TRUE(gate.Healthy(30, 1000));
  EXPECT_FALSE(gate.Healthy(29, 1000));
  EXPECT_FALSE(gate.Calm(99, 1000));
  EXPECT_TRUE(gate.Calm(100, 1000));
  gate.OrbTracked(300, 1000);
  EXPECT_FALSE(gate.active());
  // Below half the previous frame's 300 matches: a drop, whatever the absolute count.
  EXPECT_FALSE(gate.Healthy(149, 1000));
  EXPECT_TRUE(gate.Healthy(150, 1000));
  EXPECT_FALSE(gate.Calm(149, 1000));
  // A frame with more than twice (or less than half) the keypoints is not comparable.
  EXPECT_TRUE(gate.Healthy(40, 2001));
  EXPECT_FALSE(gate.Healthy(40, 2000));
  EXPECT_TRUE(gate.Healthy(40, 499));
}

TEST(FlowGate, FlowStaysOnUntilOrbIsCalmForCalmFramesInARow) {
  FlowGate gate = MakeGate();
  gate.OrbTracked(200, 1000);
  gate.SwitchOn();
  ASSERT_TRUE(gate.active());
  // ORB's matches within the flow-tracked frames, and whether the flow path is still on after.
  const std::vector<std::pair<int, bool>> script = {
      {150, true},  // calm 1
      {150, true},  // calm 2
      {90, true},   // healthy, not calm: the count starts again
      {120, true},  // calm 1
      {59, true},   // below half of 120: a drop
      {100, true},  // calm 1
      {100, true},  // calm 2
      {100, false}  // calm 3 = Flow.calmFrames: off
  };
  for (size_t i = 0; i < script.size(); ++i) {
    gate.FlowTracked(script[i].first, 1000);
    EXPECT_EQ(gate.active(), script[i].second) << "step " << i;
    EXPECT_EQ(gate.last_orb_matches(), script[i].first);
  }
  // Switching on again starts the calm count from zero.
  gate.SwitchOn();
  gate.FlowTracked(150, 1000);
  gate.FlowTracked(150, 1000);
  EXPECT_TRUE(gate.active());
  gate.SwitchOn();
  gate.FlowTracked(150, 1000);
  gate.FlowTracked(150, 1000);
  EXPECT_TRUE(gate.active());
  gate.FlowTracked(150, 1000);
  EXPECT_FALSE(gate.active());
  gate.StayOn();
  EXPECT_TRUE(gate.active());
  gate.Reset();
  EXPECT_FALSE(gate.active());
  EXPECT_EQ(gate.last_orb_matches(), 0);
  // After a reset no drop is measured against the old map's figures.
  EXPECT_TRUE(gate.Healthy(30, 1000));
}

class RecoveryAnchor : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = MakeWorld(4);
    map_ = atlas_.CreateMap();
    anchor_ = MakeFrame(world_, 0, 10, 1);
    anchor_.timestamp_ns = 5 * kFrameNs;
    anchor_.cam_from_world = CamFromWorldAt(0);
    kf_ = std::make_unique<KeyFrame>(1, anchor_, map_);
    anchor_.reference_kf = kf_.get();
  }
  Frame Later(EntityId id, int64_t timestamp_ns) const {
    Frame f = MakeFrame(world_, 1, id, 2);
    f.timestamp_ns = timestamp_ns;
    return f;
  }

  World world_;
  Atlas atlas_;
  Map* map_ = nullptr;
  Frame anchor_;
  std::unique_ptr<KeyFrame> kf_;
  FlowMatcher flow_{FlowOptions{}};
  const Eigen::Vector3d step_{0.01, -0.02, -0.25};
};

TEST_F(RecoveryAnchor, PredictsTheAnchorMovedOnByItsStepUntilTheWindowEnds) {
  RecoveryOptions options;
  options.window_s = 2.0;
  LostFrameRecovery recovery(options, world_.camera, &flow_);
  std::optional<cv::Point2d> shift;
  EXPECT_FALSE(recovery.Predict(Later(11, 6 * kFrameNs), map_, &shift));  // no anchor yet
  recovery.KeepAnchor(anchor_, Rigid3d(Eigen::Quaterniond::Identity(), step_), map_);

  const std::optional<Rigid3d> p = recovery.Predict(Later(13, 8 * kFrameNs), map_, &shift);
  ASSERT_TRUE(p);
  EXPECT_FALSE(shift);  // the matcher has no images: no shift, no turn
  const Rigid3d& a = *anchor_.cam_from_world;
  EXPECT_LT((p->translation - (a.translation + 3.0 * step_)).norm(), 1e-9);
  EXPECT_LT(RotationAngle(p->rotation * a.rotation.inverse()), 1e-9);

  // The window: Flow.recoverSeconds after the anchor is still served, a nanosecond more is not.
  const int64_t end = anchor_.timestamp_ns + 2000000000;
  EXPECT_TRUE(recovery.Predict(Later(30, end), map_, &shift));
  EXPECT_FALSE(recovery.Predict(Later(30, end + 1), map_, &shift));
  // Not a later frame, or another map: no prediction.
  EXPECT_FALSE(recovery.Predict(Later(10, 8 * kFrameNs), map_, &shift));
  EXPECT_FALSE(recovery.Predict(Later(13, 8 * kFrameNs), atlas_.CreateMap(), &shift));

  // A new anchor without a motion (after a relocalisation) keeps the previous step.
  Frame next = Later(20, 15 * kFrameNs);
  next.cam_from_world = CamFromWorldAt(5);
  next.reference_kf = kf_.get();
  recovery.KeepAnchor(next, std::nullopt, map_);
  const std::optional<Rigid3d> q = recovery.Predict(Later(22, 17 * kFrameNs), map_, &shift);
  ASSERT_TRUE(q);
  EXPECT_LT((q->translation - (CamFromWorldAt(5).translation + 2.0 * step_)).norm(), 1e-9);
  recovery.Reset();
  EXPECT_FALSE(recovery.Predict(Later(22, 17 * kFrameNs), map_, &shift));
}

TEST_F(RecoveryAnchor, OffKeepsNoAnchor) {
  RecoveryOptions options;
  options.enabled = false;
  LostFrameRecovery recovery(options, world_.camera, &flow_);
  recovery.KeepAnchor(anchor_, Rigid3d(Eigen::Quaterniond::Identity(), step_), map_);
  std::optional<cv::Point2d> shift;
  EXPECT_FALSE(recovery.Predict(Later(13, 8 * kFrameNs), map_, &shift));
}

TEST_F(RecoveryAnchor, TheShiftTurnsTheAnchorsAxisOntoTheMeasuredShift) {
  const PinholeCamera& cam = world_.camera;
  const Rigid3d& a = *anchor_.cam_from_world;
  const cv::Point2d shift(40.0, -25.0);
  const Rigid3d p = LostFrameRecovery::PredictFromAnchor(a, step_, 3.0, shift, cam);
  // The anchor's optical axis, a direction in the world, seen from the predicted pose.
  const Eigen::Vector3d axis_world = a.rotation.inverse() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = p.rotation * axis_world;
  ASSERT_GT(axis.z(), 0.0);
  EXPECT_NEAR(cam.fx * axis.x() / axis.z(), 40.0, 1e-9);
  EXPECT_NEAR(cam.fy * axis.y() / axis.z(), -25.0, 1e-9);
  // A pure turn: the camera centre is the one the step alone gives.
  const Rigid3d moved = Rigid3d(Eigen::Quaterniond::Identity(), 3.0 * step_) * a;
  EXPECT_LT((p.Inverse().translation - moved.Inverse().translation).norm(), 1e-9);
  // Without a shift the prediction is the moved anchor itself.
  const Rigid3d plain = LostFrameRecovery::PredictFromAnchor(a, step_, 3.0, std::nullopt, cam);
  EXPECT_LT((plain.translation - moved.translation).norm(), 1e-12);
  EXPECT_LT(RotationAngle(plain.rotation * moved.rotation.inverse()), 1e-12);
}

// Two views of a smooth random texture, the second shifted by (dx, dy) pixels, with keypoints
// on a grid in the first and at the shifted spots in the second, listed in another order and
// with the same descriptors.
class FlowSeedsOnAShiftedTexture : public ::testing::Test {
 protected:
  static constexpr int kDx = 3, kDy = 2;
  void SetUp() override {
    camera_ = PinholeCamera::FromHfov(640, 480, 90.0);
    cv::Mat noise(480 + 2 * 16, 640 + 2 * 16, CV_8U);
    cv::RNG rng(5);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
    cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
    img1_ = noise(cv::Rect(16, 16, 640, 480)).clone();
    img2_ = noise(cv::Rect(16 - kDx, 16 - kDy, 640, 480)).clone();  // content moves by +(dx, dy)
    std::vector<cv::KeyPoint> kps1;
    for (int y = 40; y < 440; y += 25)
      for (int x = 40; x < 600; x += 25) kps1.emplace_back(cv::Point2f(x, y), 31.f, 0.f, 1.f, 0);
    const int n = static_cast<int>(kps1.size());
    cv::Mat desc1(n, 32, CV_8U);
    cv::randu(desc1, 0, 256);
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    std::shuffle(order_.begin(), order_.end(), std::mt19937(9));
    std::vector<cv::KeyPoint> kps2;
    cv::Mat desc2(n, 32, CV_8U);
    for (int j = 0; j < n; ++j) {  // keypoint j of the second view is order_[j] of the first
      cv::KeyPoint k = kps1[order_[j]];
      k.pt += cv::Point2f(kDx, kDy);
      kps2.push_back(k);
      desc1.row(order_[j]).copyTo(desc2.row(j));
    }
    static const auto pyramid = ScalePyramid::Make(8, 1.2);
    frame1_ = Frame(1, 0, kps1, desc1, camera_, pyramid, ImageBounds::Of(camera_));
    frame2_ = Frame(2, kFrameNs, kps2, desc2, camera_, pyramid, ImageBounds::Of(camera_));
    frame1_.cam_from_world = Rigid3d();
    frame2_.cam_from_world = Rigid3d();
    map_ = atlas_.CreateMap();
  }

  PinholeCamera camera_;
  cv::Mat img1_, img2_;
  std::vector<int> order_;
  Frame frame1_, frame2_;
  Atlas atlas_;
  Map* map_ = nullptr;
  FlowMatcher flow_{FlowOptions{}};
};

TEST_F(FlowSeedsOnAShiftedTexture, SeedsTrackedToTheNextKeyFrameBecomeItsFlowLinks) {
  FlowSeedOptions options;
  options.budget = 150;
  FlowSeeds seeds(options, camera_, &flow_);
  KeyFrame kf1(1, frame1_, map_), kf2(2, frame2_, map_);
  flow_.PushFrame(img1_);
  seeds.LinkAndPlant(frame1_, &kf1, /*shaken=*/true);
  ASSERT_FALSE(seeds.Empty());
  flow_.PushFrame(img2_);
  seeds.Advance(frame2_, frame1_, map_);
  ASSERT_FALSE(seeds.Empty());
  seeds.LinkAndPlant(frame2_, &kf2, /*shaken=*/false);
  EXPECT_TRUE(seeds.Empty());  // calm: no new seeds
  EXPECT_EQ(kf2.flow_link_kf, &kf1);
  // Every link pairs a keypoint of the second view with the one of the first it shows.
  EXPECT_GE(static_cast<int>(kf2.flow_links.size()), 140);
  EXPECT_LE(static_cast<int>(kf2.flow_links.size()), 150);
  for (const auto& [cur, prev] : kf2.flow_links) EXPECT_EQ(order_[cur], prev);
}

TEST_F(FlowSeedsOnAShiftedTexture, SeedsTrackedOnASecondThreadGiveTheSameLinks) {
  FlowSeedOptions options;
  options.budget = 150;
  std::vector<std::vector<std::pair<int, int>>> links;
  for (const bool in_parallel : {false, true}) {
    FlowMatcher flow{FlowOptions{}};
    FlowSeeds seeds(options, camera_, &flow, in_parallel);
    KeyFrame kf1(1, frame1_, map_), kf2(2, frame2_, map_);
    flow.PushFrame(img1_);
    seeds.LinkAndPlant(frame1_, &kf1, /*shaken=*/true);
    flow.PushFrame(img2_);
    seeds.Advance(frame2_, frame1_, map_);
    seeds.LinkAndPlant(frame2_, &kf2, /*shaken=*/false);
    EXPECT_EQ(kf2.flow_link_kf, &kf1);
    links.push_back(kf2.flow_links);
  }
  EXPECT_GE(links[0].size(), 140u);
  EXPECT_EQ(links[0], links[1]);
}

TEST_F(FlowSeedsOnAShiftedTexture, SeedsAreDroppedWhenNotCarriedFrameToFrame) {
  FlowSeeds seeds(FlowSeedOptions{}, camera_, &flow_);
  KeyFrame kf1(1, frame1_, map_), kf2(2, frame2_, map_);
  // Calm frames plant nothing.
  flow_.PushFrame(img1_);
  seeds.LinkAndPlant(frame1_, &kf1, /*shaken=*/false);
  EXPECT_TRUE(seeds.Empty());
  seeds.LinkAndPlant(frame1_, &kf1, /*shaken=*/true);
  ASSERT_FALSE(seeds.Empty());
  // The last frame is not the one the seeds were carried to: they are dropped, and the next
  // keyframe gets no links.
  flow_.PushFrame(img2_);
  Frame other = frame1_;
  other.id = 7;
  seeds.Advance(frame2_, other, map_);
  EXPECT_TRUE(seeds.Empty());
  seeds.LinkAndPlant(frame2_, &kf2, /*shaken=*/false);
  EXPECT_TRUE(kf2.flow_links.empty());
  // Off (Flow.triangulate false): nothing planted even when shaken.
  FlowSeedOptions off;
  off.enabled = false;
  FlowSeeds none(off, camera_, &flow_);
  none.LinkAndPlant(frame2_, &kf2, /*shaken=*/true);
  EXPECT_TRUE(none.Empty());
}

}  // namespace
}  // namespace abslam
