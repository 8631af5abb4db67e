// TUM reader: separators, comments, sorting, and errors with file and line number.
#include "slam/eval/trajectory.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "slam/util/error.h"

namespace abslam::eval {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseTumTrajectory(text, "traj.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TumReader, AcceptsCommentsSeparatorsAndSorts) {
  const std::string text =
      "# timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "2.0\t4 5 6\t0,0,0,1\r\n"
      "   # indented comment\n"
      "1.0,1,2,3,0,0,0,2\n"
      "3.0 , 7 ,8, 9  0 0 1 0\n";
  const Trajectory t = ParseTumTrajectory(text, "x.txt");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.timestamps_s[0], 1.0);
  EXPECT_EQ(t.timestamps_s[1], 2.0);
  EXPECT_EQ(t.timestamps_s[2], 3.0);
  EXPECT_EQ(t.world_from_cam[0].translation, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(t.world_from_cam[1].translation, Eigen::Vector3d(4, 5, 6));
  EXPECT_NEAR(t.world_from_cam[0].rotation.w(), 1.0, 1e-15);  // normalised from w = 2
  EXPECT_NEAR(std::abs(t.world_from_cam[2].rotation.z()), 1.0, 1e-15);
  EXPECT_EQ(t.name, "x.txt");
}

TEST(TumReader, EmptyOrCommentOnlyGivesEmptyTrajectory) {
  EXPECT_TRUE(ParseTumTrajectory("", "e.txt").empty());
  EXPECT_TRUE(ParseTumTrajectory("# only\n\n  \n", "e.txt").empty());
}

TEST(TumReader, WrongFieldCountNamesFileAndLine) {
  const std::string e = ErrorOf("# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  EXPECT_NE(e.find("traj.txt:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("found 7"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("1 0 0 0 0 0 0 1 9\n").find("traj.txt:1:"), std::string::npos);
}

TEST(TumReader, NanAndInfAreErrorsWithLine) {
  const std::string e1 = ErrorOf("1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n");
  EXPECT_NE(e1.find("traj.txt:2:"), std::string::npos) << e1;
  EXPECT_NE(e1.find("tx"), std::string::npos) << e1;
  const std::string e2 = ErrorOf("\n\n\n1 0 0 0 0 0 -inf 1\n");
  EXPECT_NE(e2.find("traj.txt:4:"), std::string::npos) << e2;
  const std::string e3 = ErrorOf("1 0 0 1e999 0 0 0 1\n");
  EXPECT_NE(e3.find("traj.txt:1:"), std::string::npos) << e3;
}

TEST(TumReader, NotANumberAndZeroQuaternion) {
  EXPECT_NE(ErrorOf("1 0 0 0 0 0 0 1\n2 0 0 0x 0 0 0 1\n").find("traj.txt:2:"), std::string::npos);
  EXPECT_NE(ErrorOf("1 0 0 0 0 0 0 0\n").find("traj.txt:1: quaternion"), std::string::npos);
}

TEST(TumReader, DuplicateTimestampNamesBothLines) {
  const std::string e = ErrorOf("1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n# x\n1.0 0 0 0 0 0 0 1\n");
  EXPECT_NE(e.find("traj.txt:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("line 1"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate"), std::string::npos) << e;
}

TEST(TumReader, MissingFileNamesTheFile) {
  try {
    ReadTumTrajectory("/nonexistent/dir/est_traj.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/est_traj.txt"), std::string::npos);
  }
}

TEST(TumReader, ReadsFile) {
  const std::string path =
      testing::TempDir() + "/reader_test_traj_" + std::to_string(getpid()) + ".txt";
  {
    std::ofstream f(path);
    f << "0.5 1 2 3 0 0 0 1\n0.25 0 0 0 0 0 0 1\n";
  }
  const Trajectory t = ReadTumTrajectory(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.timestamps_s[0], 0.25);
  EXPECT_EQ(t.name, path);
  EXPECT_NEAR(PathLength(t), std::sqrt(14.0), 1e-15);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace abslam::eval
