// Kidnapped camera on real frames: the KITTI 07 clip played twice (frames 0-159, then 0-159
// again, timestamps continuing at 0.1 s, ground truth repeated). The second pass starts 90 m
// from where the first ended, so tracking fails there; place recognition must find the place
// again (relocalisation over the whole map, or a merge of the map started after the loss).
// Both modes, deterministic runner: one map at the end holding frames of both passes,
// completion >= 0.95 over the 320 frames, ATE <= 1 %.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/common/real_data.h"
#include "tests/slam/system/clip_sequence.h"
#include "tests/slam/system/generated_run.h"

namespace abslam {
namespace {

namespace fs = std::filesystem;

// The clip twice in a temporary KITTI folder (images as symbolic links). Returns the first
// timestamp of the second pass, in seconds.
double BuildTwicePlayedClip(const fs::path& clip, const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir / "image_0");
  fs::copy_file(clip / "calib.txt", dir / "calib.txt");
  const std::vector<std::string> times = testing::DataLines(clip / "times.txt");
  const std::vector<std::string> gt = testing::DataLines(clip / "groundtruth.txt");
  EXPECT_EQ(times.size(), 160u);
  EXPECT_EQ(gt.size(), 160u);
  const double pass = std::stod(times.back()) + 0.1;
  std::ofstream t_out(dir / "times.txt"), gt_out(dir / "groundtruth.txt");
  char buf[64];
  for (int p = 0; p < 2; ++p) {
    for (size_t i = 0; i < times.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.6f", std::stod(times[i]) + p * pass);
      t_out << buf << '\n';
      gt_out << buf << gt[i].substr(gt[i].find(' ')) << '\n';
      char source[32], target[32];
      std::snprintf(source, sizeof source, "%06zu.png", i);
      std::snprintf(target, sizeof target, "%06zu.png", p * times.size() + i);
      fs::create_symlink(fs::absolute(clip / "image_0" / source), dir / "image_0" / target);
    }
  }
  return pass;
}

class KidnappedKitti : public ::testing::TestWithParam<bool> {
 protected:
  static void SetUpTestSuite() {
    sequence_ = new testing::ClipSequence("kidnapped-kitti", BuildTwicePlayedClip);
  }
  static void TearDownTestSuite() {
    delete sequence_;
    sequence_ = nullptr;
  }
  static testing::ClipSequence* sequence_;
};

testing::ClipSequence* KidnappedKitti::sequence_ = nullptr;

TEST_P(KidnappedKitti, FindsThePlaceAgainAndEndsWithOneMapOfBothPasses) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  ASSERT_EQ(OpenSequence(sequence_->dir()).frames.size(), 320u);
  const testing::EvaluatedRun r = testing::RunDeterministic(sequence_->dir(), GetParam());
  const RunSummary& s = r.summary;
  const eval::EvalResult& e = r.eval;
  int first_pass = 0, second_pass = 0;
  for (const auto& p : r.trajectory) {
    (p.timestamp_ns * 1e-9 < sequence_->value() - 0.05 ? first_pass : second_pass)++;
  }
  std::printf(
      "mode %s: maps %d, poses %d + %d, relocalisations %d, merges %zu, completion %.3f, ATE "
      "%.3f %%\n",
      GetParam() ? "ab" : "orb", s.maps, first_pass, second_pass, s.relocalisations,
      s.merges.size(), e.completion, e.ate_pct);
  RecordProperty("completion", std::to_string(e.completion));
  RecordProperty("ate_pct", std::to_string(e.ate_pct));
  EXPECT_EQ(s.maps, 1);
  EXPECT_GE(first_pass, 100);
  EXPECT_GE(second_pass, 100);
  EXPECT_GE(s.relocalisations + static_cast<int>(s.merges.size()), 1);
  EXPECT_GE(e.completion, 0.95);
  EXPECT_LE(e.ate_pct, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Modes, KidnappedKitti, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "ab" : "orb"; });

}  // namespace
}  // namespace abslam
