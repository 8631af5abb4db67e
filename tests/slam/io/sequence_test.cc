#include "slam/io/sequence.h"

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {
using namespace testing_io;

const char* kSensorYaml = R"(# General sensor definitions.
sensor_type: camera
comment: VI-Sensor cam0 (MT9M034)
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
rate_hz: 20
resolution: [64, 48]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
)";

// A folder as docs/formats.md describes it (EuRoC index, TUM index and timestamps beside).
fs::path EurocFixture(const std::string& name) {
  const fs::path root = FreshDir(name);
  const fs::path cam0 = root / "mav0" / "cam0";
  WriteText(cam0 / "data.csv",
            "#timestamp [ns],filename\n1000000000,1000000000.png\r\n"
            "1050000000,1050000000.png\n1100000000, 1100000000.png\n");
  WriteText(cam0 / "sensor.yaml", kSensorYaml);
  for (const char* ns : {"1000000000", "1050000000", "1100000000"}) {
    WritePng(cam0 / "data" / (std::string(ns) + ".png"), 64, 48);
  }
  WriteText(root / "rgb.txt", "# timestamp filename\n1.0 mav0/cam0/data/1000000000.png\n");
  return root;
}

TEST(OpenSequence, EurocLayout) {
  const fs::path root = EurocFixture("euroc");
  const Sequence seq = OpenSequence(root);
  EXPECT_EQ(seq.layout, "euroc");
  EXPECT_EQ(seq.camera.fx, 458.654);
  EXPECT_EQ(seq.camera.fy, 457.296);
  EXPECT_EQ(seq.camera.cx, 367.215);
  EXPECT_EQ(seq.camera.cy, 248.375);
  EXPECT_EQ(seq.camera.dist[0], -0.28340811);
  EXPECT_EQ(seq.camera.dist[1], 0.07395907);
  EXPECT_EQ(seq.camera.dist[2], 0.00019359);
  EXPECT_EQ(seq.camera.dist[3], 1.76187114e-05);
  EXPECT_EQ(seq.camera.dist[4], 0.0);
  EXPECT_EQ(seq.camera.width, 64);
  EXPECT_EQ(seq.camera.height, 48);
  EXPECT_EQ(seq.fps, 20.0);
  EXPECT_FALSE(seq.rgb);
  EXPECT_FALSE(seq.groundtruth_tum);
  ASSERT_EQ(seq.frames.size(), 3u);
  EXPECT_EQ(seq.frames[0].timestamp_ns, 1000000000LL);
  EXPECT_EQ(seq.frames[2].timestamp_ns, 1100000000LL);
  EXPECT_EQ(seq.frames[1].image_path, root / "mav0/cam0/data/1050000000.png");
  const std::optional<cv::Mat> image = LoadImage(seq.frames[2]);
  ASSERT_TRUE(image);
  EXPECT_EQ(image->cols, 64);
  EXPECT_EQ(image->type(), CV_8UC1);
}

TEST(OpenSequence, RootCalibYamlWinsAndGroundTruthIsFound) {
  const fs::path root = EurocFixture("calib");
  WriteText(root / "calib.yaml",
            "%YAML:1.0\nFile.version: \"1.0\"\nCamera.type: \"PinHole\"\nCamera1.fx: 300.0\n"
            "Camera1.fy: 301.0\nCamera1.cx: 31.5\nCamera1.cy: 23.5\nCamera.width: 64\n"
            "Camera.height: 48\nCamera.fps: 25\nCamera.RGB: 1\n");
  WriteText(root / "groundtruth.txt", "# timestamp tx ty tz qx qy qz qw\n");
  const Sequence seq = OpenSequence(root);
  EXPECT_EQ(seq.camera.fx, 300.0);
  EXPECT_EQ(seq.camera.fy, 301.0);
  EXPECT_EQ(seq.camera.cx, 31.5);
  EXPECT_FALSE(seq.camera.HasDistortion());  // calib.yaml has no distortion keys
  EXPECT_EQ(seq.fps, 25.0);
  EXPECT_TRUE(seq.rgb);
  ASSERT_TRUE(seq.groundtruth_tum);
  EXPECT_EQ(*seq.groundtruth_tum, root / "groundtruth.txt");
  // calib.yaml alone is a calibration too.
  fs::remove(root / "mav0/cam0/sensor.yaml");
  EXPECT_EQ(OpenSequence(root).camera.fx, 300.0);
}

// calib.yaml as sim/writer writes it (OpenCV header, IMU matrix, viewer keys).
TEST(OpenSequence, GeneratorCalibYaml) {
  const fs::path root = EurocFixture("generator");
  WriteText(root / "calib.yaml", R"(%YAML:1.0
---
# ORB-SLAM3 settings (File.version 1.0) for an abslam generated sequence.
File.version: "1.0"

Camera.type: "PinHole"
Camera1.fx: 320.000000000
Camera1.fy: 320.000000000
Camera1.cx: 319.500000000
Camera1.cy: 239.500000000

Camera.width: 640
Camera.height: 480
Camera.fps: 30
Camera.RGB: 0

ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7

IMU.T_b_c1: !!opencv-matrix
  rows: 4
  cols: 4
  dt: f
  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
IMU.NoiseGyro: 0.00016968
IMU.Frequency: 200.0

Viewer.KeyFrameSize: 0.05
Viewer.ViewpointF: 500.0
)");
  const Sequence seq = OpenSequence(root);
  EXPECT_EQ(seq.layout, "euroc");
  EXPECT_EQ(seq.camera.fx, 320.0);
  EXPECT_EQ(seq.camera.cx, 319.5);
  EXPECT_EQ(seq.camera.width, 640);
  EXPECT_EQ(seq.camera.height, 480);
  EXPECT_FALSE(seq.camera.HasDistortion());
  EXPECT_EQ(seq.fps, 30.0);
  EXPECT_FALSE(seq.rgb);
}

TEST(OpenSequence, TumLayoutWithCameraTxt) {
  const fs::path root = FreshDir("tum");
  WriteText(root / "rgb.txt",
            "# color images\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n# timestamp filename\n"
            "1305031102.175304 rgb/1305031102.175304.png\n"
            "1305031102.211214 rgb/1305031102.211214.png\n");
  WriteText(root / "camera.txt", "Pinhole 517.3 516.5 318.6 255.3 0\n640 480\ncrop\n640 480\n");
  WritePng(root / "rgb/1305031102.175304.png", 640, 480);
  const Sequence seq = OpenSequence(root);
  EXPECT_EQ(seq.layout, "tum");
  ASSERT_EQ(seq.frames.size(), 2u);
  EXPECT_EQ(seq.frames[0].timestamp_ns, 1305031102175304000LL);
  EXPECT_EQ(seq.frames[1].timestamp_ns, 1305031102211214000LL);
  EXPECT_EQ(seq.frames[1].image_path, root / "rgb/1305031102.211214.png");
  EXPECT_EQ(seq.camera.fx, 517.3);
  EXPECT_EQ(seq.camera.cy, 255.3);
  EXPECT_EQ(seq.camera.width, 640);
  EXPECT_EQ(seq.camera.height, 480);
  EXPECT_NEAR(seq.fps, 1.0 / 0.03591, 1e-9);
  EXPECT_FALSE(LoadImage(seq.frames[1]));  // listed but missing: skipped, not fatal
}

TEST(OpenSequence, TumLayoutWithLegacySettingsAndRelativeCameraTxt) {
  const fs::path root = FreshDir("tum2");
  WriteText(root / "rgb.txt", "1.5 a.png\n1.6 b.png\n");
  WriteText(root / "calib.yaml",
            "%YAML:1.0\nCamera.fx: 500.0\nCamera.fy: 500.0\nCamera.cx: 320.0\nCamera.cy: 240.0\n"
            "Camera.k1: 0.1\nCamera.k2: -0.2\nCamera.p1: 0.001\nCamera.p2: -0.002\n"
            "Camera.k3: 0.05\nCamera.width: 640\nCamera.height: 480\n");
  Sequence seq = OpenSequence(root);
  EXPECT_EQ(seq.camera.fx, 500.0);
  EXPECT_EQ(seq.camera.dist[0], 0.1);
  EXPECT_EQ(seq.camera.dist[1], -0.2);
  EXPECT_EQ(seq.camera.dist[2], 0.001);
  EXPECT_EQ(seq.camera.dist[3], -0.002);
  EXPECT_EQ(seq.camera.dist[4], 0.05);
  fs::remove(root / "calib.yaml");
  WriteText(root / "camera.txt", "RadTan 0.5 0.625 0.5 0.5 0.1 0.2 0.3 0.4\n640 480\n");
  seq = OpenSequence(root);
  EXPECT_EQ(seq.camera.fx, 320.0);
  EXPECT_EQ(seq.camera.fy, 300.0);
  EXPECT_EQ(seq.camera.cx, 319.5);
  EXPECT_EQ(seq.camera.cy, 239.5);
  EXPECT_EQ(seq.camera.dist[3], 0.4);
}

TEST(OpenSequence, KittiLayout) {
  const fs::path root = FreshDir("kitti");
  WriteText(root / "times.txt", "0.000000e+00\n1.000000e-01\n2.000000e-01\n3.000000e-01\n");
  WriteText(root / "calib.txt",
            "P0: 7.0e+02 0.0 6.0e+02 0.0 0.0 7.1e+02 1.8e+02 0.0 0.0 0.0 1.0 0.0\n"
            "P1: 7.0e+02 0.0 6.0e+02 -3.8e+02 0.0 7.1e+02 1.8e+02 0.0 0.0 0.0 1.0 0.0\n");
  for (int i = 0; i < 4; ++i)
    WritePng(root / "image_0" / ("00000" + std::to_string(i) + ".png"), 80, 40);
  WriteText(root / "groundtruth.txt", "0.0 0 0 0 0 0 0 1\n");
  const Sequence seq = OpenSequence(root);
  EXPECT_EQ(seq.layout, "kitti");
  ASSERT_EQ(seq.frames.size(), 4u);
  EXPECT_EQ(seq.frames[3].timestamp_ns, 300000000LL);
  EXPECT_EQ(seq.frames[3].image_path, root / "image_0/000003.png");
  EXPECT_EQ(seq.camera.fx, 700.0);
  EXPECT_EQ(seq.camera.fy, 710.0);
  EXPECT_EQ(seq.camera.cx, 600.0);
  EXPECT_EQ(seq.camera.cy, 180.0);
  EXPECT_EQ(seq.camera.width, 80);
  EXPECT_EQ(seq.camera.height, 40);
  EXPECT_NEAR(seq.fps, 10.0, 1e-9);
  EXPECT_TRUE(seq.groundtruth_tum);
}

TEST(OpenSequence, RealKittiClip) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const fs::path root = testing_data::KittiClip();
  const Sequence seq = OpenSequence(root);
  EXPECT_EQ(seq.layout, "kitti");
  ASSERT_EQ(seq.frames.size(), 160u);
  EXPECT_EQ(seq.camera.width, 1226);
  EXPECT_EQ(seq.camera.height, 370);
  EXPECT_EQ(seq.camera.fx, 707.0912);
  EXPECT_EQ(seq.camera.fy, 707.0912);
  EXPECT_EQ(seq.camera.cx, 601.8873);
  EXPECT_EQ(seq.camera.cy, 183.1104);
  EXPECT_FALSE(seq.camera.HasDistortion());
  EXPECT_EQ(seq.frames.front().timestamp_ns, 0);
  EXPECT_EQ(seq.frames.back().timestamp_ns, 16533760000LL);
  EXPECT_NEAR(seq.fps, 159 / 16.53376, 1e-9);
  EXPECT_TRUE(seq.groundtruth_tum);
  const std::optional<cv::Mat> image = LoadImage(seq.frames[159]);
  ASSERT_TRUE(image);
  EXPECT_EQ(image->size(), cv::Size(1226, 370));
  EXPECT_EQ(image->type(), CV_8UC1);
}

TEST(OpenSequence, MissingCalibrationNamesTheFileExpected) {
  fs::path root = EurocFixture("nocalib");
  fs::remove(root / "mav0/cam0/sensor.yaml");
  std::string error = ErrorOf([&] { OpenSequence(root); });
  EXPECT_NE(error.find("missing calibration"), std::string::npos) << error;
  EXPECT_NE(error.find("mav0/cam0/sensor.yaml"), std::string::npos) << error;

  root = FreshDir("tum");
  WriteText(root / "rgb.txt", "1.0 a.png\n");
  error = ErrorOf([&] { OpenSequence(root); });
  EXPECT_NE(error.find("camera.txt"), std::string::npos) << error;

  root = FreshDir("kitti");
  WriteText(root / "times.txt", "0.0\n");
  fs::create_directories(root / "image_0");
  error = ErrorOf([&] { OpenSequence(root); });
  EXPECT_NE(error.find("calib.txt"), std::string::npos) << error;
  WriteText(root / "calib.txt", "P1: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  error = ErrorOf([&] { OpenSequence(root); });
  EXPECT_NE(error.find("P0"), std::string::npos) << error;
}

TEST(OpenSequence, EmptyMissingAndUnknownFolders) {
  const fs::path root = FreshDir("empty");
  EXPECT_EQ(ErrorOf([&] { OpenSequence(root); }), "'" + root.string() + "': empty folder");
  EXPECT_NE(ErrorOf([&] { OpenSequence(root / "nope"); }).find("no such folder"),
            std::string::npos);
  WriteText(root / "notes.txt", "hello\n");
  EXPECT_NE(ErrorOf([&] { OpenSequence(root); }).find("not a sequence folder"), std::string::npos);
  WriteText(root / "rgb.txt", "# only comments\n");
  WriteText(root / "camera.txt", "1 1 0.5 0.5 0\n10 10\n");
  EXPECT_NE(ErrorOf([&] { OpenSequence(root); }).find("no frames"), std::string::npos);
}

// An isolated out-of-order row is a recoverable fault ("swapped timestamps"): the row is
// left out with a warning and listed in Sequence::skipped; the rest of the index is kept.
TEST(OpenSequence, IsolatedOutOfOrderRowIsSkippedAndRecorded) {
  // KITTI: lines 3 and 4 swapped. Line 4 (image 3, stamp 0.2) is not after line 3 (0.3); the
  // next line (0.4) continues from 0.3, so line 4 is the one left out.
  fs::path root = FreshDir("kitti_swap");
  WriteText(root / "calib.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  WriteText(root / "times.txt", "0.0\n0.1\n0.3\n0.2\n0.4\n0.5\n");
  for (int i = 0; i < 6; ++i)
    WritePng(root / "image_0" / ("00000" + std::to_string(i) + ".png"), 8, 6);
  Sequence seq = OpenSequence(root);
  ASSERT_EQ(seq.frames.size(), 5u);
  EXPECT_EQ(seq.frames[2].timestamp_ns, 300000000LL);
  EXPECT_EQ(seq.frames[2].image_path, root / "image_0/000002.png");
  EXPECT_EQ(seq.frames[3].timestamp_ns, 400000000LL);
  EXPECT_EQ(seq.frames[3].image_path, root / "image_0/000004.png");  // image i stays with line i+1
  ASSERT_EQ(seq.skipped.size(), 1u);
  EXPECT_EQ(seq.skipped[0].line, 4);
  EXPECT_EQ(seq.skipped[0].index, root / "times.txt");
  EXPECT_EQ(seq.skipped[0].timestamp_ns, 200000000LL);
  EXPECT_EQ(seq.skipped[0].image_path, root / "image_0/000003.png");
  EXPECT_NE(seq.skipped[0].reason.find("0.200000000 s is not after the previous one (0.300000000"),
            std::string::npos)
      << seq.skipped[0].reason;

  // EuRoC: a repeated stamp on the last row.
  root = EurocFixture("order");
  WriteText(root / "mav0/cam0/data.csv",
            "#timestamp [ns],filename\n1000000000,a.png\n1050000000,b.png\n1050000000,c.png\n");
  seq = OpenSequence(root);
  ASSERT_EQ(seq.frames.size(), 2u);
  ASSERT_EQ(seq.skipped.size(), 1u);
  EXPECT_EQ(seq.skipped[0].line, 4);
  EXPECT_EQ(seq.skipped[0].image_path.filename(), "c.png");

  // TUM: one stamp far ahead (line 6 = 9.0) breaks the order at line 7; leaving out line 7 would
  // not help (8 < 9), leaving out its predecessor does: line 6 is the skipped one.
  root = FreshDir("tum_outlier");
  WriteText(root / "camera.txt", "100 100 50 50 0\n100 100\n");
  WriteText(root / "rgb.txt",
            "# c\n# c\n1.0 a.png\n2.0 b.png\n3.0 c.png\n9.0 d.png\n4.0 e.png\n5.0 f.png\n");
  WritePng(root / "a.png", 100, 100);
  seq = OpenSequence(root);
  ASSERT_EQ(seq.frames.size(), 5u);
  EXPECT_EQ(seq.frames[3].timestamp_ns, 4000000000LL);
  EXPECT_EQ(seq.frames[3].image_path, root / "e.png");
  ASSERT_EQ(seq.skipped.size(), 1u);
  EXPECT_EQ(seq.skipped[0].line, 6);
  EXPECT_EQ(seq.skipped[0].image_path, root / "d.png");

  // Two isolated inversions, kIsolationRows apart: both skipped.
  root = FreshDir("kitti_two");
  WriteText(root / "calib.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  std::string times;
  std::vector<int> order;
  for (int i = 0; i < 2 * kIsolationRows + 4; ++i) order.push_back(i);
  std::swap(order[2], order[3]);
  std::swap(order[2 + kIsolationRows + 1], order[3 + kIsolationRows + 1]);
  for (int i : order) times += std::to_string(i) + ".0\n";
  WriteText(root / "times.txt", times);
  WritePng(root / "image_0/000000.png", 8, 6);
  seq = OpenSequence(root);
  EXPECT_EQ(seq.frames.size(), order.size() - 2);
  ASSERT_EQ(seq.skipped.size(), 2u);
  EXPECT_EQ(seq.skipped[0].line, 4);
  EXPECT_EQ(seq.skipped[1].line, 4 + kIsolationRows + 1);
}

// Beyond isolated inversions the index is broken: exit 2 naming the first line out of order.
TEST(OpenSequence, NonMonotonicTimestampsNameFileAndFirstBadLine) {
  fs::path root = EurocFixture("order");
  // Two consecutive rows behind: not isolated.
  WriteText(root / "mav0/cam0/data.csv",
            "#timestamp [ns],filename\n1000000000,a.png\n1050000000,b.png\n1040000000,c.png\n"
            "1030000000,d.png\n1100000000,e.png\n");
  std::string error = ErrorOf([&] { OpenSequence(root); });
  EXPECT_NE(error.find("mav0/cam0/data.csv:4: timestamp 1.040000000 s is not after the previous "
                       "one (1.050000000 s): timestamps must increase"),
            std::string::npos)
      << error;

  // A reversed file.
  root = FreshDir("tum");
  WriteText(root / "camera.txt", "100 100 50 50 0\n100 100\n");
  WriteText(root / "rgb.txt", "# c\n# c\n# c\n3.0 a.png\n2.0 b.png\n1.5 c.png\n1.0 d.png\n");
  error = ErrorOf([&] { OpenSequence(root); });
  EXPECT_NE(error.find("rgb.txt:5: timestamp 2.000000000 s"), std::string::npos) << error;

  // Two inversions closer than kIsolationRows: the first one is the line named.
  root = FreshDir("kitti");
  WriteText(root / "calib.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  WriteText(root / "times.txt", "0.0\n0.1\n0.3\n0.2\n0.4\n0.6\n0.5\n0.7\n");
  fs::create_directories(root / "image_0");
  error = ErrorOf([&] { OpenSequence(root); });
  EXPECT_NE(error.find("times.txt:4: timestamp 0.200000000 s"), std::string::npos) << error;
}

TEST(OpenSequence, UnreadableIndexNamesTheLine) {
  const fs::path root = EurocFixture("garbage");
  WriteText(root / "mav0/cam0/data.csv", "#timestamp [ns],filename\n1000000000,a.png\nhello\n");
  const std::string error = ErrorOf([&] { OpenSequence(root); });
  EXPECT_NE(error.find("data.csv:3: expected '<timestamp_ns>,<filename>'"), std::string::npos)
      << error;
  WriteText(root / "mav0/cam0/sensor.yaml", "intrinsics: [1, 2\n");
  WriteText(root / "mav0/cam0/data.csv", "1,a.png\n");
  EXPECT_NE(ErrorOf([&] { OpenSequence(root); }).find("sensor.yaml: malformed YAML"),
            std::string::npos);
}

TEST(OpenSequence, TenThousandFramesAreAnIndexOnly) {
  const fs::path root = EurocFixture("long");
  std::string csv = "#timestamp [ns],filename\n";
  for (int i = 0; i < 10000; ++i) {
    const std::string ns = std::to_string(1000000000LL + i * 50000000LL);
    csv += ns + "," + ns + ".png\n";
  }
  WriteText(root / "mav0/cam0/data.csv", csv);
  const Sequence seq = OpenSequence(root);
  ASSERT_EQ(seq.frames.size(), 10000u);
  EXPECT_EQ(seq.frames.back().timestamp_ns, 1000000000LL + 9999 * 50000000LL);
}

TEST(OpenSequence, EurocNanosecondStampsAreExact) {
  const fs::path root = EurocFixture("stamps");
  WriteText(root / "mav0/cam0/data.csv",
            "#timestamp [ns],filename\n1403636579763555584,1403636579763555584.png\n"
            "1403636579813555456,1403636579813555456.png\n");
  const Sequence seq = OpenSequence(root);
  ASSERT_EQ(seq.frames.size(), 2u);
  EXPECT_EQ(seq.frames[0].timestamp_ns, 1403636579763555584LL);
  EXPECT_EQ(seq.frames[1].timestamp_ns, 1403636579813555456LL);
}

TEST(LoadImage, CorruptOrMissingImagesGiveNothing) {
  const fs::path root = FreshDir("corrupt");
  WritePng(root / "good.png", 32, 32);
  const std::string good = ReadFileToString(root / "good.png");
  WriteText(root / "truncated.png", good.substr(0, good.size() / 2));
  WriteText(root / "garbage.png", std::string("\x89PNG\r\n\x1a\n", 8) + std::string(200, 'x'));
  WriteText(root / "empty.png", "");
  EXPECT_TRUE(LoadImage({0, root / "good.png"}));
  EXPECT_FALSE(LoadImage({1, root / "truncated.png"}));
  EXPECT_FALSE(LoadImage({2, root / "garbage.png"}));
  EXPECT_FALSE(LoadImage({3, root / "empty.png"}));
  EXPECT_FALSE(LoadImage({4, root / "missing.png"}));
  EXPECT_FALSE(LoadImage({5, root}));  // a folder
}

}  // namespace
}  // namespace abslam
