// The threaded runner's pipelining on real footage: a Tracker given each next image ahead
// (Tracker::SetNextImage, the next frame's ORB extraction on a second thread) tracks the first
// frames of the KITTI clip in AB mode exactly as one that extracts in place.
#include <gtest/gtest.h>

#include "slam/io/sequence.h"
#include "slam/system/system.h"
#include "slam/tracking/tracker.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {

struct Tracked {
  std::vector<TrackOutput> outputs;
  std::vector<FrameRecord> records;
  int extracted_ahead = 0;
};

Tracked TrackClip(const Sequence& seq, int n_frames, bool ahead) {
  const SystemOptions options = MakeSystemOptions(seq, nullptr, true);
  Atlas atlas;
  Tracker tracker(
      options.tracking, seq.camera, &atlas, [] { return true; }, [] {});
  Tracked t;
  std::optional<cv::Mat> next = LoadImage(seq.frames[0]);
  for (int i = 0; i < n_frames; ++i) {
    const std::optional<cv::Mat> image = std::move(next);
    next = LoadImage(seq.frames[i + 1]);
    if (ahead && next) tracker.SetNextImage(*next, seq.frames[i + 1].timestamp_ns, seq.rgb);
    EXPECT_TRUE(image.has_value());
    t.outputs.push_back(tracker.Track(*image, seq.frames[i].timestamp_ns, seq.rgb));
  }
  t.records = tracker.records();
  t.extracted_ahead = tracker.frames_extracted_ahead();
  return t;
}

TEST(ExtractionAheadRun, TracksTheKittiClipAsExtractionInPlace) {
  if (!testing_data::HaveKittiClip()) GTEST_SKIP() << testing_data::KittiClipMissing();
  const Sequence seq = OpenSequence(testing_data::KittiClip());
  constexpr int kFrames = 40;
  ASSERT_GT(seq.frames.size(), static_cast<size_t>(kFrames));
  const Tracked in_place = TrackClip(seq, kFrames, false);
  const Tracked ahead = TrackClip(seq, kFrames, true);
  EXPECT_EQ(in_place.extracted_ahead, 0);
  // All but the first frame, and those whose extractor the state changed (initialisation).
  EXPECT_GE(ahead.extracted_ahead, kFrames - 5);
  int tracked = 0;
  for (int i = 0; i < kFrames; ++i) {
    const TrackOutput& a = in_place.outputs[i];
    const TrackOutput& b = ahead.outputs[i];
    EXPECT_EQ(a.state, b.state) << "frame " << i;
    EXPECT_EQ(a.n_features, b.n_features) << "frame " << i;
    EXPECT_EQ(a.n_orb_matches, b.n_orb_matches) << "frame " << i;
    EXPECT_EQ(a.n_flow_matches, b.n_flow_matches) << "frame " << i;
    EXPECT_EQ(a.n_inliers, b.n_inliers) << "frame " << i;
    tracked += a.state == FrameOutcome::kOk ? 1 : 0;
  }
  EXPECT_GE(tracked, kFrames / 2);  // the comparison covers tracked frames, not only init
  ASSERT_EQ(in_place.records.size(), ahead.records.size());
  for (size_t i = 0; i < in_place.records.size(); ++i) {
    const Rigid3d& a = in_place.records[i].cam_from_ref;
    const Rigid3d& b = ahead.records[i].cam_from_ref;
    EXPECT_EQ(a.translation, b.translation) << "frame " << i;
    EXPECT_EQ(a.rotation.coeffs(), b.rotation.coeffs()) << "frame " << i;
  }
}

}  // namespace
}  // namespace abslam
