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
               {false, "7bea3b4eec23e719e997547de3370f99d0b8fc34c66ee0123ed7fe5b453d81b3",
                "9af3164712779924c50c8aeb98f2e7d8fd6e5d92cd5270073bb4a79afb165734"},
               SIZE_MAX);
}

TEST_F(GeneratedRunBytes, SnowyDayFourSecondsAb) {
  ASSERT_TRUE(sequence_->ok()) << "abslam generate failed";
  ExpectPinned(OpenSequence(sequence_->dir()),
               {true, "de16d3aa0fca7345bdb164989bad67a49e80ebb3f21ed426748d80a69c5b82e5",
                "42bfa8aa7126bd4bd2a2a0e6a1356397d4d5ab6bbc28fe2e7b909b08240f1706"},
               SIZE_MAX);
}

TEST(KittiSliceBytes, Orb) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  ExpectPinned(OpenSequence(testing_data::KittiClip()),
               {false, "491cae3fbfcb916f3788992195e38e84a4a93efba66f003bf0cfcf0f253296e8",
                "7796ad72489fe53c69012285ada72d050e453a73bf20d2bbf663b139316f339d"},
               kClipFrames);
}

TEST(KittiSliceBytes, Ab) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  ExpectPinned(OpenSequence(testing_data::KittiClip()),
               {true, "791a65dfd4d076ab8a430e52326b97eb37c9d14e0ff77ef7bfb1c1ae39e3acde",
                "2adedba31b125b1cbb050a2609ba14a3409a182e3fab70de7341569d788ab219"},
               kClipFrames);
}

}  // namespace
}  // namespace abslam
