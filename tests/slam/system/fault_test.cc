// Faults that must not stop a run: an all-black and an all-white frame, a corrupt
// image file, a repeated frame and a dropped (missing) frame, on a 40-frame KITTI-layout copy of
// the real clip. The run goes on, every input frame has a STATS row, and tracking resumes.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "slam/io/sequence.h"
#include "slam/system/system.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {

namespace fs = std::filesystem;
const fs::path kClip = testing_data::KittiClip();

std::string Name(int i) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d.png", i);
  return buf;
}

TEST(Faults, BadFramesKeepTheRunGoing) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const fs::path dir =
      fs::temp_directory_path() / ("abslam-system-faults-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "image_0");
  fs::copy_file(kClip / "calib.txt", dir / "calib.txt");
  constexpr int kFrames = 40;
  {
    std::ifstream in(kClip / "times.txt");
    std::ofstream out(dir / "times.txt");
    std::string line;
    for (int i = 0; i < kFrames && std::getline(in, line); ++i) out << line << "\n";
  }
  for (int i = 0; i < kFrames; ++i)
    fs::copy_file(kClip / "image_0" / Name(i), dir / "image_0" / Name(i));
  const cv::Mat like = cv::imread((kClip / "image_0" / Name(0)).string(), cv::IMREAD_GRAYSCALE);
  cv::imwrite((dir / "image_0" / Name(20)).string(), cv::Mat(like.size(), CV_8U, cv::Scalar(0)));
  cv::imwrite((dir / "image_0" / Name(21)).string(), cv::Mat(like.size(), CV_8U, cv::Scalar(255)));
  { std::ofstream((dir / "image_0" / Name(22)).string(), std::ios::binary) << "not a png at all"; }
  fs::copy_file(dir / "image_0" / Name(23), dir / "image_0" / Name(24),
                fs::copy_options::overwrite_existing);
  fs::remove(dir / "image_0" / Name(30));

  const Sequence seq = OpenSequence(dir);
  SystemOptions options = MakeSystemOptions(seq, nullptr, /*ab_mode=*/true);
  options.deterministic = true;
  std::vector<StampedPose> trajectory;
  std::vector<FrameStats> stats;
  RunSummary summary;
  ASSERT_NO_THROW(summary = RunSequence(seq, options, &trajectory, &stats));
  ASSERT_EQ(stats.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(stats[20].n_features, 0);
  EXPECT_NE(stats[20].state, "ok");
  EXPECT_NE(stats[22].state, "ok");  // unreadable: skipped
  EXPECT_NE(stats[30].state, "ok");  // dropped
  int tracked_after = 0;
  for (int i = 31; i < kFrames; ++i) tracked_after += stats[i].state == "ok" ? 1 : 0;
  EXPECT_GE(tracked_after, 5) << "tracking did not resume after the faults";
  EXPECT_GE(trajectory.size(), 10u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace abslam
