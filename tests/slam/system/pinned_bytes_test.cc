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
               {false, "6a762433197a127a25c3529be1971a6209c1b40906ca9458c2bf956a4bb6a32f",
                "550e065735cfe4325e2a17d8d72a35125dfbdc893c1e7e1c71709f6e7f53ac45"},
               SIZE_MAX);
}

TEST_F(GeneratedRunBytes, SnowyDayFourSecondsAb) {
  ASSERT_TRUE(sequence_->ok()) << "abslam generate failed";
  ExpectPinned(OpenSequence(sequence_->dir()),
               {true, "4834a1954ca6c8e878274962f73282769ba6222caddfd49db6af9bd5bd554d98",
                "24db5c9f1e769cd2f57787094128aae83583031523461db65372951646af023d"},
               SIZE_MAX);
}

TEST(KittiSliceBytes, Orb) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  ExpectPinned(OpenSequence(testing_data::KittiClip()),
               {false, "13dc7f66d55652c97882c3f6b454c2a68b731eb0a8b6d3f17b7eed0df6bd3da3",
                "2179a6e7a49a4bb49bbb05edbc3ce9e7d59137e9de37ea95cf0d413b1134a8ba"},
               kClipFrames);
}

TEST(KittiSliceBytes, Ab) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  ExpectPinned(OpenSequence(testing_data::KittiClip()),
               {true, "b3c29c066dc7d81af3e02162608c44a9fcd0025ad967502091296ae3dc2f7f38",
                "698834090f161b7651c689d5406dc30b4872f406d6e790308c7f46d825fa37ab"},
               kClipFrames);
}

}  // namespace
}  // namespace abslam
