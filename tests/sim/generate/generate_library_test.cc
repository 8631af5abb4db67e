// sim::GenerateSequence as a library call, into an in-memory sink with placeholder images: frame
// order and count, metadata, the post-render stage hook, progress and interruption.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "sim/generate/generate.h"
#include "sim/generate/image_stage.h"
#include "sim/scenario/scenario.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

class MemorySink : public FrameSink {
 public:
  void AddImage(int64_t timestamp_ns, const cv::Mat& image) override {
    stamps.push_back(timestamp_ns);
    images.push_back(image.clone());
  }
  void AddDepth(int64_t timestamp_ns, const cv::Mat& depth_m) override {
    depth_stamps.push_back(timestamp_ns);
    (void)depth_m;
  }
  void Finish(const SequenceMeta& m) override {
    finished = true;
    meta = m;
  }
  void Abort() noexcept override { aborted = true; }

  std::vector<int64_t> stamps, depth_stamps;
  std::vector<cv::Mat> images;
  SequenceMeta meta;
  bool finished = false, aborted = false;
};

Scenario ShortScenario(double duration_s) {
  Scenario s;
  s.name = "library-test";
  s.scene = "none";
  s.duration_s = duration_s;
  s.camera.width = 64;
  s.camera.height = 48;
  return s;
}

GenerateOptions Placeholders() {
  GenerateOptions o;
  o.placeholder_images = true;
  return o;
}

TEST(GenerateSequence, FramesInOrderWithMetadata) {
  const Scenario s = ShortScenario(1.0);
  MemorySink sink;
  const GenerateReport r = GenerateSequence(s, Placeholders(), sink);
  ASSERT_TRUE(sink.finished);
  EXPECT_FALSE(sink.aborted);
  EXPECT_EQ(r.interrupted_by, 0);
  EXPECT_FALSE(r.rendered);
  EXPECT_EQ(r.frames, MaxFrames(s));
  EXPECT_EQ(MaxFrames(s), 31);  // 1 s at 30 fps, both ends included
  ASSERT_EQ(sink.stamps.size(), size_t(r.frames));
  ASSERT_EQ(sink.meta.frames.size(), sink.stamps.size());
  for (size_t i = 0; i < sink.stamps.size(); ++i) {
    EXPECT_EQ(sink.meta.frames[i].timestamp_ns, sink.stamps[i]);
    EXPECT_EQ(sink.images[i].at<uint8_t>(0, 0), uint8_t(i));  // placeholder carries its index
  }
  EXPECT_EQ(sink.stamps[1] - sink.stamps[0], 33333333);
  // At 10 m/s (the default) the camera covers about 10 m in the second.
  EXPECT_NEAR(r.path_length_m, 10.0, 1.0);
  EXPECT_NEAR(sink.meta.path_length_m, r.path_length_m, 1e-12);
  EXPECT_FALSE(r.stalled);
  EXPECT_TRUE(sink.depth_stamps.empty());
  EXPECT_FALSE(sink.meta.imu.empty());
  EXPECT_LE(sink.meta.imu.back().timestamp_ns, sink.stamps.back());
}

TEST(GenerateSequence, DepthFollowsEveryImage) {
  MemorySink sink;
  GenerateOptions o = Placeholders();
  o.depth = true;
  GenerateSequence(ShortScenario(0.2), o, sink);
  EXPECT_EQ(sink.depth_stamps, sink.stamps);
  EXPECT_TRUE(sink.meta.has_depth);
}

TEST(GenerateSequence, SameInputSameFrames) {
  MemorySink a, b;
  GenerateSequence(ShortScenario(0.5), Placeholders(), a);
  GenerateSequence(ShortScenario(0.5), Placeholders(), b);
  ASSERT_EQ(a.meta.frames.size(), b.meta.frames.size());
  for (size_t i = 0; i < a.meta.frames.size(); ++i) {
    EXPECT_EQ(a.meta.frames[i].world_from_cam.translation,
              b.meta.frames[i].world_from_cam.translation);
  }
  ASSERT_EQ(a.meta.imu.size(), b.meta.imu.size());
  EXPECT_EQ(a.meta.imu.back().accel, b.meta.imu.back().accel);
}

TEST(GenerateSequence, InterruptAbortsTheSink) {
  std::atomic<int> stop{15};
  GenerateOptions o = Placeholders();
  o.interrupt = &stop;
  MemorySink sink;
  const GenerateReport r = GenerateSequence(ShortScenario(1.0), o, sink);
  EXPECT_EQ(r.interrupted_by, 15);
  EXPECT_TRUE(sink.aborted);
  EXPECT_FALSE(sink.finished);
  EXPECT_TRUE(sink.stamps.empty());
}

TEST(GenerateSequence, TooShortRouteAbortsAndThrows) {
  Scenario s = ShortScenario(1.0);
  s.road.route = {{0.0, 0.0}, {0.05, 0.0}};
  MemorySink sink;
  EXPECT_THROW(GenerateSequence(s, Placeholders(), sink), InputError);
  EXPECT_TRUE(sink.aborted);
  EXPECT_FALSE(sink.finished);
}

TEST(GenerateSequence, ProgressOncePerFrame) {
  std::vector<int64_t> seen;
  GenerateOptions o = Placeholders();
  o.progress = [&](int64_t k, int64_t total, double) {
    EXPECT_EQ(total, 7);
    seen.push_back(k);
  };
  MemorySink sink;
  GenerateSequence(ShortScenario(0.2), o, sink);
  ASSERT_EQ(seen.size(), 7u);
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], int64_t(i));
}

TEST(ImageStages, RunInOrder) {
  struct AddOne : ImageStage {
    cv::Mat Apply(const cv::Mat& image, const FrameInfo& frame) override {
      last_index = frame.index;
      return image + 1;
    }
    int64_t last_index = -1;
  };
  struct Double : ImageStage {
    cv::Mat Apply(const cv::Mat& image, const FrameInfo&) override { return image * 2; }
  };
  ImageStages stages;
  stages.push_back(std::make_unique<AddOne>());
  stages.push_back(std::make_unique<Double>());
  const cv::Mat in(2, 2, CV_8UC1, cv::Scalar(10));
  const cv::Mat out = ApplyImageStages(stages, in, FrameInfo{5, 0, 0.008});
  EXPECT_EQ(out.at<uint8_t>(1, 1), 22);  // (10 + 1) * 2, not 10 * 2 + 1
  EXPECT_EQ(in.at<uint8_t>(1, 1), 10);   // the input is left alone
  EXPECT_EQ(static_cast<AddOne&>(*stages[0]).last_index, 5);
  EXPECT_TRUE(ImageStagesFromScenario(ShortScenario(1.0)).empty());
}

}  // namespace
}  // namespace abslam::sim
