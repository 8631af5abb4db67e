// Relocalisation over the whole atlas on real frames. The KITTI 07 clip: frames 0-159 (map 0),
// 4 s of black frames (past the lost timeout: map 0 is kept and a new map starts), frames
// 80-159 again (map 1, with merging off so it stays a map of its own), then frames 0-79: the
// camera is carried from map 1's end to a place only map 0 knows. Tracking, lost in map 1,
// finds the place through place recognition in map 0 and continues there. Both modes,
// deterministic runner.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "tests/common/real_data.h"
#include "tests/slam/system/clip_sequence.h"
#include "tests/slam/system/generated_run.h"

namespace abslam {
namespace {

namespace fs = std::filesystem;

constexpr int kBlackFrames = 40;  // 4 s at 10 Hz, past Tracking.lostTimeout (3 s)

// The clip's frames in the order above in a temporary KITTI folder (images as symbolic links,
// black frames written), timestamps at 0.1 s. Black frames repeat the last ground-truth pose.
// Returns the first timestamp of the last part (frames 0-79), in seconds.
double BuildSequence(const fs::path& clip, const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir / "image_0");
  fs::copy_file(clip / "calib.txt", dir / "calib.txt");
  const std::vector<std::string> gt = testing::DataLines(clip / "groundtruth.txt");
  EXPECT_EQ(gt.size(), 160u);
  std::vector<int> order;  // clip frame, or -1 for a black frame
  for (int i = 0; i < 160; ++i) order.push_back(i);
  for (int i = 0; i < kBlackFrames; ++i) order.push_back(-1);
  for (int i = 80; i < 160; ++i) order.push_back(i);
  const size_t last_part = order.size();
  for (int i = 0; i < 80; ++i) order.push_back(i);
  const cv::Mat black = cv::Mat::zeros(
      cv::imread((clip / "image_0" / "000000.png").string(), cv::IMREAD_UNCHANGED).size(), CV_8U);
  std::ofstream t_out(dir / "times.txt"), gt_out(dir / "groundtruth.txt");
  char buf[64], name[32], source[32];
  int pose = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f", 0.1 * k);
    std::snprintf(name, sizeof name, "%06zu.png", k);
    if (order[k] >= 0) {
      pose = order[k];
      std::snprintf(source, sizeof source, "%06d.png", order[k]);
      fs::create_symlink(fs::absolute(clip / "image_0" / source), dir / "image_0" / name);
    } else {
      EXPECT_TRUE(cv::imwrite((dir / "image_0" / name).string(), black));
    }
    t_out << buf << '\n';
    gt_out << buf << gt[pose].substr(gt[pose].find(' ')) << '\n';
  }
  return 0.1 * last_part;
}

class AtlasRelocalisation : public ::testing::TestWithParam<bool> {
 protected:
  static void SetUpTestSuite() {
    sequence_ = new testing::ClipSequence("atlas-reloc", BuildSequence);
  }
  static void TearDownTestSuite() {
    delete sequence_;
    sequence_ = nullptr;
  }
  static testing::ClipSequence* sequence_;
};

testing::ClipSequence* AtlasRelocalisation::sequence_ = nullptr;

TEST_P(AtlasRelocalisation, FindsAPlaceOfAnOlderMapAndContinuesInIt) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  ASSERT_EQ(OpenSequence(sequence_->dir()).frames.size(), 360u);
  const testing::EvaluatedRun r = testing::RunDeterministic(
      sequence_->dir(), GetParam(), [](SystemOptions* o) { o->loop.merge = false; });
  const RunSummary& s = r.summary;
  // The trajectory is the largest map's: map 0, with the first and the last part.
  int first = 0, middle = 0, last = 0;
  for (const auto& p : r.trajectory) {
    const double t = p.timestamp_ns * 1e-9;
    (t < 16.0 ? first : t < sequence_->value() - 0.05 ? middle : last)++;
  }
  std::printf("mode %s: maps %d, poses %d + %d + %d, relocalisations %d, merges %zu, ATE %.3f %%\n",
              GetParam() ? "ab" : "orb", s.maps, first, middle, last, s.relocalisations,
              s.merges.size(), r.eval.ate_pct);
  EXPECT_EQ(s.maps, 2);  // map 1 is left as it was
  EXPECT_TRUE(s.merges.empty());
  EXPECT_GE(s.relocalisations, 1);
  EXPECT_GE(first, 150);
  EXPECT_EQ(middle, 0);  // map 1's frames are not in map 0
  EXPECT_GE(last, 70);   // found again in map 0 within the first 10 frames
  EXPECT_LE(r.eval.ate_pct, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Modes, AtlasRelocalisation, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "ab" : "orb"; });

}  // namespace
}  // namespace abslam
