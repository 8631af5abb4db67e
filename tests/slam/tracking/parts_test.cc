// Unit tests of the tracking parts on their own: the frame outcome names, the motion model, the
// initializer's reference handling, and the relocalizer with and without a candidate source,
// on a map the tracker builds from the synthetic world.
#include <gtest/gtest.h>

#include <random>

#include "slam/mapping/local_mapper.h"
#include "slam/tracking/initializer.h"
#include "slam/tracking/motion_model.h"
#include "slam/tracking/relocalizer.h"
#include "slam/tracking/tracker.h"
#include "synthetic_world.h"

namespace abslam {
namespace {

using namespace testing_world;

TEST(FrameOutcome, NamesRoundTripAndTrackedMeansAPose) {
  for (FrameOutcome o :
       {FrameOutcome::kInit, FrameOutcome::kOk, FrameOutcome::kLost, FrameOutcome::kRelocalized}) {
    EXPECT_EQ(ParseFrameOutcome(ToString(o)), o);
  }
  EXPECT_STREQ(ToString(FrameOutcome::kRelocalized), "relocalized");
  EXPECT_FALSE(ParseFrameOutcome("OK").has_value());
  EXPECT_TRUE(IsTracked(FrameOutcome::kOk));
  EXPECT_TRUE(IsTracked(FrameOutcome::kRelocalized));
  EXPECT_FALSE(IsTracked(FrameOutcome::kLost));
  EXPECT_FALSE(IsTracked(FrameOutcome::kInit));
}

TEST(MotionModel, MotionIsTheLastRelativePoseAndPredictionRepeatsIt) {
  const World w = MakeWorld(1);
  MotionModel motion;
  EXPECT_FALSE(motion.HasLastPose());
  Frame first = MakeFrame(w, 0, 1, 1);
  first.cam_from_world = CamFromWorldAt(0);
  motion.StartAt(first);
  EXPECT_TRUE(motion.HasLastPose());
  EXPECT_FALSE(motion.HasMotion());
  Frame second = MakeFrame(w, 1, 2, 2);
  second.cam_from_world = CamFromWorldAt(1);
  motion.UpdateMotion(second, /*tracked=*/true);
  ASSERT_TRUE(motion.HasMotion());
  const Rigid3d expected = CamFromWorldAt(1) * CamFromWorldAt(0).Inverse();
  EXPECT_LT((motion.cur_from_last()->translation - expected.translation).norm(), 1e-12);
  motion.SetLast(std::move(second), /*tracked=*/true);
  // Constant velocity: the prediction for frame 2 is the motion applied once more.
  const Rigid3d predicted = motion.Predict();
  const Rigid3d by_hand = expected * CamFromWorldAt(1);
  EXPECT_LT((predicted.translation - by_hand.translation).norm(), 1e-12);
  EXPECT_LT(RotationAngle(predicted.rotation * by_hand.rotation.inverse()), 1e-12);
  // An untracked frame leaves neither a last frame nor a motion.
  Frame third = MakeFrame(w, 2, 3, 3);
  motion.UpdateMotion(third, /*tracked=*/false);
  motion.SetLast(std::move(third), /*tracked=*/false);
  EXPECT_FALSE(motion.HasMotion());
  EXPECT_FALSE(motion.HasLastPose());
}

TEST(Initializer, FramesWithTooFewKeypointsNeverStartAMap) {
  const World w = MakeWorld(2);
  Atlas atlas;
  Map* map = atlas.CreateMap();
  Initializer init(InitializerOptions{}, Initializer::Shared{}, w.camera, nullptr);
  for (int k = 0; k < 3; ++k) {
    Frame frame = MakeFrame(w, k, k + 1, k);
    frame.keypoints.resize(50);  // at most 100 keypoints: no reference
    Frame small(frame.id, frame.timestamp_ns, frame.keypoints, frame.descriptors.rowRange(0, 50),
                w.camera, frame.pyramid, frame.bounds);
    TrackOutput out;
    const Initializer::Result r = init.Step(&small, map, k, &out);
    EXPECT_EQ(r.outcome, Initializer::Outcome::kWaiting);
    EXPECT_EQ(out.state, FrameOutcome::kInit);
  }
  EXPECT_EQ(map->NumKeyFrames(), 0);
}

TEST(Initializer, TwoViewsOfTheWorldGiveTheInitialMap) {
  const World w = MakeWorld(3);
  Atlas atlas;
  Map* map = atlas.CreateMap();
  Initializer init(InitializerOptions{}, Initializer::Shared{}, w.camera, nullptr);
  Frame reference = MakeFrame(w, 0, 1, 1);
  TrackOutput out0;
  EXPECT_EQ(init.Step(&reference, map, 0, &out0).outcome, Initializer::Outcome::kWaiting);
  Frame frame = MakeFrame(w, 8, 2, 2);  // 2 m ahead: ample parallax
  TrackOutput out;
  const Initializer::Result r = init.Step(&frame, map, 1, &out);
  ASSERT_EQ(r.outcome, Initializer::Outcome::kInitialised);
  EXPECT_EQ(r.reference_record, 0u);
  EXPECT_EQ(r.reference_timestamp_ns, 0);
  EXPECT_EQ(map->NumKeyFrames(), 2);
  EXPECT_GE(static_cast<int>(r.points.size()), 50);
  EXPECT_EQ(out.state, FrameOutcome::kOk);
  ASSERT_EQ(out.new_keyframes.size(), 2u);
  EXPECT_EQ(frame.reference_kf, r.second);
}

// Counts its calls and offers fixed keyframes.
class FixedCandidates : public KeyFrameCandidateSource {
 public:
  explicit FixedCandidates(std::vector<KeyFrame*> keyframes) : keyframes_(std::move(keyframes)) {}
  std::vector<KeyFrame*> Candidates(const Frame&, const Map&) override {
    ++calls;
    return keyframes_;
  }
  int calls = 0;

 private:
  std::vector<KeyFrame*> keyframes_;
};

class RelocalizerOnABuiltMap : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = MakeWorld(7);
    TrackingOptions options;
    options.flow_enabled = false;
    options.fps = 10;
    tracker_ = std::make_unique<Tracker>(
        options, world_.camera, &atlas_, [] { return true; }, [] {});
    LocalMapper mapper;
    std::mt19937 rng(3);
    for (int k = 0; k < 30; ++k) {
      std::vector<cv::KeyPoint> kps;
      cv::Mat desc;
      Observe(world_, CamFromWorldAt(k), &rng, &kps, &desc);
      const TrackOutput out = tracker_->TrackKeypoints(kps, desc, int64_t(k) * kFrameNs);
      for (KeyFrame* kf : out.new_keyframes) mapper.ProcessKeyFrame(kf);
    }
    map_ = atlas_.active();
  }
  // The tracked pose of frame k (records hold it relative to the reference keyframe).
  Rigid3d TrackedPose(int k) const {
    const FrameRecord& r = tracker_->records()[k];
    return r.cam_from_ref * r.reference_kf->cam_from_world();
  }

  World world_;
  Atlas atlas_;
  std::unique_ptr<Tracker> tracker_;
  Map* map_ = nullptr;
};

TEST_F(RelocalizerOnABuiltMap, NearestKeyFramesRelocaliseAFrameAtItsTrackedPose) {
  ASSERT_GE(map_->NumKeyFrames(), 3);
  Relocalizer reloc(world_.camera, 0);
  Frame frame = MakeFrame(world_, 20, 1000, 99);
  TrackOutput out;
  const Rigid3d tracked = TrackedPose(20);
  KeyFrame* kf = reloc.Relocalize(&frame, *map_, tracked.Inverse().translation, &out);
  ASSERT_NE(kf, nullptr);
  EXPECT_EQ(frame.reference_kf, kf);
  ASSERT_TRUE(frame.cam_from_world);
  const double scale =
      (TrackedPose(29).Inverse().translation - TrackedPose(0).Inverse().translation).norm();
  EXPECT_LT((frame.cam_from_world->Inverse().translation - tracked.Inverse().translation).norm(),
            0.02 * scale);
  EXPECT_GE(frame.NumTrackedPoints(), 50);
}

TEST_F(RelocalizerOnABuiltMap, ACandidateSourceIsTriedAfterTheNearestKeyFrames) {
  Relocalizer reloc(world_.camera, 0);
  Map* empty = atlas_.CreateMap();  // nothing near: only the source can help
  Frame frame = MakeFrame(world_, 20, 1000, 99);
  TrackOutput out;
  EXPECT_EQ(reloc.Relocalize(&frame, *empty, std::nullopt, &out), nullptr);
  FixedCandidates source(map_->KeyFrames());
  reloc.SetCandidateSource(&source);
  KeyFrame* kf = reloc.Relocalize(&frame, *empty, std::nullopt, &out);
  EXPECT_EQ(source.calls, 1);
  ASSERT_NE(kf, nullptr);
  EXPECT_EQ(kf->map(), map_);
  // A source offering nothing useful leaves the frame untracked.
  FixedCandidates none({});
  reloc.SetCandidateSource(&none);
  Frame again = MakeFrame(world_, 20, 1001, 98);
  EXPECT_EQ(reloc.Relocalize(&again, *empty, std::nullopt, &out), nullptr);
  EXPECT_EQ(none.calls, 1);
  EXPECT_FALSE(again.cam_from_world);
}

}  // namespace
}  // namespace abslam
