// Scenario test on real footage under shake: the KITTI 07 clip shaken by 5 deg (seed 0, 10 ms
// exposure, as `abslam stress` makes it) and run in AB mode with the original's 2000 features.
// There ORB's two-view matches against the reference (100-250 of 2000 keypoints, snapped up to
// 3 px off) give ambiguous or low-parallax solutions for 30 frames; the live KLT tracks at their
// sub-pixel positions (Flow.initGeometry) give an unambiguous solution within the first dozen.
// At 6 deg (seed 3) with 1000 features, frames are lost to blur and turn, and relocalisation
// against keyframes fails for the whole timeout while the view stays shaken; the search from
// the last tracked pose, turned by the measured image shift (Flow.recover), takes most of them
// back. With 2000 features the map holds through those frames on its own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "sim/shake/shake.h"
#include "slam/eval/evaluate.h"
#include "slam/io/sequence.h"
#include "slam/io/settings.h"
#include "slam/system/system.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {

namespace fs = std::filesystem;
const fs::path kClip = testing_data::KittiClip();

struct ShakenRun {
  int first_tracked = -1;  // index of the first frame with state "ok"
  double completion = 0.0;
};

ShakenRun RunAb(const fs::path& dir, bool init_geometry, bool recover = true,
                int n_features = 2000) {
  const Sequence seq = OpenSequence(dir);
  Settings settings;
  settings.n_features = n_features;  // 2000: the original's (1226 px wide), as the stress runs it
  SystemOptions options = MakeSystemOptions(seq, &settings, /*ab_mode=*/true);
  options.deterministic = true;
  options.tracking.init.flow_geometry = init_geometry;
  options.tracking.recovery.enabled = recover;
  std::vector<StampedPose> trajectory;
  std::vector<FrameStats> stats;
  RunSequence(seq, options, &trajectory, &stats);
  ShakenRun r;
  for (size_t i = 0; i < stats.size(); ++i) {
    if (stats[i].state == "ok") {
      r.first_tracked = static_cast<int>(i);
      break;
    }
  }
  eval::Trajectory est;
  est.name = "estimate";
  for (const auto& p : trajectory) est.Add(p.timestamp_ns * 1e-9, p.world_from_cam);
  r.completion =
      eval::EvaluateTrajectories(eval::ReadTumTrajectory(dir / "groundtruth.txt"), est).completion;
  return r;
}

fs::path ShakenClip(double amplitude_deg, int seed = 0) {
  const fs::path dir =
      fs::temp_directory_path() / ("abslam-shaken-kitti-" + std::to_string(::getpid()) + "-" +
                                   std::to_string(int(amplitude_deg)) + "-" + std::to_string(seed));
  fs::remove_all(dir);
  ShakeOptions shake;
  shake.vibration.amplitude_deg = amplitude_deg;
  shake.vibration.seed = seed;
  shake.exposure_ms = 10.0;
  const ShakeSummary s = ShakeSequence(kClip, dir, shake);
  EXPECT_EQ(s.frames, 160);
  return dir;
}

TEST(ShakenKitti, AbInitialisesFromTrackGeometryAndCompletesAtFiveDegrees) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const fs::path dir = ShakenClip(5.0);

  const ShakenRun with = RunAb(dir, true);
  const ShakenRun without = RunAb(dir, false);
  std::printf(
      "5 deg s0: first tracked frame %d / %d, completion %.3f / %.3f (track geometry on / "
      "off)\n",
      with.first_tracked, without.first_tracked, with.completion, without.completion);
  fs::remove_all(dir);
  EXPECT_GE(with.first_tracked, 0);
  EXPECT_LE(with.first_tracked, 12);
  EXPECT_LT(with.first_tracked, without.first_tracked);
  EXPECT_GE(with.completion, 0.9);
}

TEST(ShakenKitti, AbRecoversLostFramesFromThePredictedPoseAtSixDegrees) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const fs::path dir = ShakenClip(6.0, 3);
  const ShakenRun with = RunAb(dir, true, true, 1000);
  const ShakenRun without = RunAb(dir, true, false, 1000);
  std::printf("6 deg s3, 1000 features: completion %.3f / %.3f (recovery on / off)\n",
              with.completion, without.completion);
  fs::remove_all(dir);
  EXPECT_GE(with.completion, 0.7);
  EXPECT_GE(with.completion - without.completion, 0.25);
}

}  // namespace
}  // namespace abslam
