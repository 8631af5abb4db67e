// Pins the exact output of the SLAM: the sha256 of TRAJ.txt (and of STATS.csv without its
// timing column) for a short generated run of a shaken scenario and for the first frames of the
// real KITTI clip, in both modes, under the deterministic runner. Any change of behaviour fails
// here, so it is made on purpose: update the pinned values in a commit of its own that says why.
// A refactor of slam/ keeps them; tests/slam/system/same_bytes.sh checks the whole standard suite.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "generated_run.h"
#include "sim/writer/sha256.h"
#include "slam/io/sequence.h"
#include "slam/io/trajectory_io.h"
#include "slam/system/system.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {

constexpr size_t kClipFrames = 60;  // the slice of the clip: a few seconds, both modes stay fast

struct Digest {
  std::string traj, stats;
};

Digest RunDigest(Sequence seq, bool ab_mode, size_t max_frames) {
  if (seq.frames.size() > max_frames) seq.frames.resize(max_frames);
  SystemOptions options = MakeSystemOptions(seq, nullptr, ab_mode);
  options.deterministic = true;
  std::vector<StampedPose> trajectory;
  std::vector<FrameStats> stats;
  // The frame callback sees every frame once, in order, and leaves the outputs as they are.
  int calls = 0;
  const int total = static_cast<int>(seq.frames.size());
  RunSequence(seq, options, &trajectory, &stats, [&calls, total](int done, int n) {
    ++calls;
    EXPECT_EQ(done, calls);
    EXPECT_EQ(n, total);
  });
  EXPECT_EQ(calls, total);
  return {sim::Sha256Hex(TumTrajectoryText(trajectory)),
          sim::Sha256Hex(StatsCsvText(stats, /*timings=*/false))};
}

// The pinned values (sha256 of TRAJ.txt, of STATS.csv as --deterministic writes it).
struct Pinned {
  bool ab_mode;
  const char* traj;
  const char* stats;
};

class GeneratedRunBytes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sequence_ = new testing::GeneratedSequence("high-speed-bumps-snowy-day", 4.0);
  }
  static void TearDownTestSuite() {
    delete sequence_;
    sequence_ = nullptr;
  }
  static testing::GeneratedSequence* sequence_;
};
testing::GeneratedSequence* GeneratedRunBytes::sequence_ = nullptr;

void ExpectPinned(const Sequence& seq, const Pinned& pinned, size_t max_frames) {
  const Digest d = RunDigest(seq, pinned.ab_mode, max_frames);
  EXPECT_EQ(d.traj, pinned.traj) << "TRAJ.txt of mode " << (pinned.ab_mode ? "ab" : "orb");
  EXPECT_EQ(d.stats, pinned.stats) << "STATS.csv of mode " << (pinned.ab_mode ? "ab" : "orb");
}

TEST_F(GeneratedRunBytes, SnowyDayFourSecondsOrb) {
  ASSERT_TRUE(sequence_->ok()) << "abslam generate failed";
  ExpectPinned(OpenSequence(sequence_->dir()),
               {false, "aea88e174532a7d8c14e93c2054f4e9d847bf3672ad9469b70c491b468268824",
                "a54d987c9fb042ab2a91301c5ffd276afbb68701406a89c77307062338c53930"},
               SIZE_MAX);
}

TEST_F(GeneratedRunBytes, SnowyDayFourSecondsAb) {
  ASSERT_TRUE(sequence_->ok()) << "abslam generate failed";
  ExpectPinned(OpenSequence(sequence_->dir()),
               {true, "6d885f623c7da4faced8a762c722f84deccb01efd3fc8a2dca906147107140b5",
                "2305fe3f14aa6830ad574c39941570907e4465468feee4f0d3cf51cab357740c"},
               SIZE_MAX);
}

TEST(KittiSliceBytes, Orb) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  ExpectPinned(OpenSequence(testing_data::KittiClip()),
               {false, "9eb4d92fdb67dba18ef281fe8e38d38cf9e8d6574703282b413a14d9124b0d28",
                "7ccfd791d2f04a2b748312d6fd4d84ff740176d60a6ee727e699a203f22a9f30"},
               kClipFrames);
}

TEST(KittiSliceBytes, Ab) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  ExpectPinned(OpenSequence(testing_data::KittiClip()),
               {true, "67af76d4c1b5cb02194dc0cee2dc329f45083a7383574ad5f245c5862aeb73d1",
                "8e1039376eb2377e701507940f07c2523ee4b15479a8309ab9f9ade86f21e360"},
               kClipFrames);
}

}  // namespace
}  // namespace abslam
