#include "slam/io/trajectory_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "io_test_util.h"
#include "slam/io/text_util.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam {
namespace {
using namespace testing_io;

TEST(TextUtil, SecondsToNanosecondsExactly) {
  EXPECT_EQ(ParseSecondsToNs("1305031102.175304"), 1305031102175304000LL);
  EXPECT_EQ(ParseSecondsToNs("0.000000"), 0);
  EXPECT_EQ(ParseSecondsToNs("16.533760"), 16533760000LL);
  EXPECT_EQ(ParseSecondsToNs(" 1.0000000015 "), 1000000002LL);  // rounded at the 10th digit
  EXPECT_EQ(ParseSecondsToNs("-0.5"), -500000000LL);
  EXPECT_EQ(ParseSecondsToNs("1.5e-3"), 1500000LL);
  EXPECT_EQ(ParseSecondsToNs("12"), 12000000000LL);
  EXPECT_FALSE(ParseSecondsToNs("abc"));
  EXPECT_FALSE(ParseSecondsToNs("1.2.3"));
  EXPECT_FALSE(ParseSecondsToNs(""));
  EXPECT_FALSE(ParseSecondsToNs("9999999999.0"));                       // beyond int64 nanoseconds
  EXPECT_EQ(ParseInt64("1403636579763555584"), 1403636579763555584LL);  // EuRoC, 19 digits
  EXPECT_EQ(ParseInt64("-42"), -42);
  EXPECT_FALSE(ParseInt64("99999999999999999999"));
  EXPECT_FALSE(ParseInt64("12a"));
  EXPECT_EQ(FormatSeconds(1305031102175304000LL), "1305031102.175304000");
  EXPECT_EQ(FormatSeconds(-1), "-0.000000001");
  EXPECT_EQ(FormatSeconds(0), "0.000000000");
}

TEST(TrajectoryIo, TumLinesNineDecimalsAndRoundTrip) {
  const fs::path dir = FreshDir("traj");
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 1, 0)));
  std::vector<StampedPose> poses = {
      {1000000001LL, Rigid3d()},
      {2500000000LL, Rigid3d(q, Eigen::Vector3d(1.25, -2.0, 3.123456789))}};
  const fs::path path = dir / "TRAJ.txt";
  WriteTumTrajectory(path, poses);
  const std::string text = ReadFileToString(path);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "1.000000001 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 "
            "1.000000000");
  const std::string second = text.substr(text.find('\n') + 1);
  EXPECT_EQ(second.substr(0, 49), "2.500000000 1.250000000 -2.000000000 3.123456789 ");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temp
  const std::vector<StampedPose> back = ReadTumTrajectory(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].timestamp_ns, 2500000000LL);
  EXPECT_NEAR(back[1].world_from_cam.translation.z(), 3.123456789, 1e-12);
  EXPECT_NEAR(back[1].world_from_cam.rotation.angularDistance(q), 0.0, 1e-8);
}

TEST(TrajectoryIo, ReadErrorsNameTheLine) {
  const fs::path dir = FreshDir("bad");
  WriteText(dir / "gt.txt", "# header\n0.0 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 1\n");
  const std::string error = ErrorOf([&] { ReadTumTrajectory(dir / "gt.txt"); });
  EXPECT_NE(error.find("gt.txt:3"), std::string::npos) << error;
}

TEST(TrajectoryIo, StatsCsvHeaderAndRows) {
  const fs::path dir = FreshDir("stats");
  FrameStats row;
  row.timestamp_ns = 1000000000LL + 50000000LL;
  row.state = "ok";
  row.n_features = 1000;
  row.n_orb_matches = 310;
  row.n_flow_matches = 0;
  row.n_inliers = 250;
  row.flow_budget = 500;
  row.map_points = 4000;
  row.keyframes = 12;
  row.track_ms = 12.3456;
  row.map_id = 1;
  WriteStatsCsv(dir / "STATS.csv", {row});
  EXPECT_EQ(ReadFileToString(dir / "STATS.csv"),
            "timestamp,state,n_features,n_orb_matches,n_flow_matches,n_inliers,flow_budget,"
            "map_points,keyframes,track_ms,map_id\n"
            "1.050000000,ok,1000,310,0,250,500,4000,12,12.346,1\n");
  EXPECT_THROW(WriteStatsCsv(dir / "no" / "such" / "STATS.csv", {row}), InputError);

  // --deterministic: the timing cell is empty and the timings go to the sidecar.
  row.track_cpu_ms = 11.0004;
  EXPECT_EQ(StatsCsvText({row}, false),
            "timestamp,state,n_features,n_orb_matches,n_flow_matches,n_inliers,flow_budget,"
            "map_points,keyframes,track_ms,map_id\n"
            "1.050000000,ok,1000,310,0,250,500,4000,12,,1\n");
  row.extract_ms = 4.25;
  row.extract_cpu_ms = 4.0004;
  EXPECT_EQ(TimingCsvText({row}),
            "timestamp,track_ms,track_cpu_ms,extract_ms,extract_cpu_ms\n"
            "1.050000000,12.346,11.000,4.250,4.000\n");
  EXPECT_EQ(TimingSidecarPath("out/STATS.csv"), fs::path("out/STATS.timing.csv"));
  EXPECT_EQ(TimingSidecarPath("stats"), fs::path("stats.timing.csv"));
}

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(TrajectoryIo, CheckWritableNamesThePathAndLeavesNothing) {
  const fs::path dir = FreshDir("writable");
  WriteText(dir / "plainfile", "x");
  CheckWritable(dir / "TRAJ.txt", "-o");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"plainfile"});
  std::string error = ErrorOf([&] { CheckWritable(dir / "plainfile" / "STATS.csv", "--stats"); });
  EXPECT_NE(error.find("--stats " + (dir / "plainfile" / "STATS.csv").string()), std::string::npos)
      << error;
  error = ErrorOf([&] { CheckWritable(dir / "nope" / "TRAJ.txt", "-o"); });
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
  error = ErrorOf([&] { CheckWritable(dir, "-o"); });
  EXPECT_NE(error.find("is a folder"), std::string::npos) << error;
  EXPECT_EQ(Names(dir), std::vector<std::string>{"plainfile"});
}

TEST(TrajectoryIo, WriteFilesAtomicIsAllOrNothing) {
  const fs::path dir = FreshDir("together");
  WriteText(dir / "plainfile", "x");
  const std::string error = ErrorOf([&] {
    WriteFilesAtomic({{dir / "TRAJ.txt", "traj\n"}, {dir / "plainfile" / "STATS.csv", "s\n"}});
  });
  EXPECT_NE(error.find("plainfile/STATS.csv"), std::string::npos) << error;
  EXPECT_EQ(Names(dir), std::vector<std::string>{"plainfile"});  // no TRAJ.txt, no temporaries
  WriteFilesAtomic({{dir / "TRAJ.txt", "traj\n"}, {dir / "STATS.csv", "s\n"}});
  EXPECT_EQ(ReadFileToString(dir / "TRAJ.txt"), "traj\n");
  EXPECT_EQ(ReadFileToString(dir / "STATS.csv"), "s\n");
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"STATS.csv", "TRAJ.txt", "plainfile"}));
}

}  // namespace
}  // namespace abslam
