// Writer: SHA-256 vectors; a written sequence read back by slam/io's OpenSequence, calib.yaml
// through cv::FileStorage with ORB-SLAM3 v1.0 keys and types, manifest hashes, atomicity.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <sstream>

#include "sim/writer/sequence_writer.h"
#include "sim/writer/sha256.h"
#include "slam/io/sequence.h"
#include "slam/util/error.h"
#include "tests/common/abslam_shell.h"

namespace abslam::sim {
namespace {
namespace fs = std::filesystem;

using testing_shell::Slurp;

fs::path TempRoot() {
  const fs::path root =
      fs::temp_directory_path() / ("abslam-writer-test-" + std::to_string(::getpid()));
  fs::create_directories(root);
  return root;
}

SequenceMeta MakeMeta(int n) {
  SequenceMeta m;
  m.camera = PinholeCamera::FromHfov(64, 48, 90.0);
  m.fps = 30;
  m.body_from_cam = Rigid3d(Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5), Eigen::Vector3d(0.5, 0, 1.0));
  for (int k = 0; k < n; ++k) {
    CameraSample f;
    f.index = k;
    f.timestamp_ns = (int64_t(k) * 1000000000 + 15) / 30;
    f.world_from_cam = Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.3 * k, 0, 1.6));
    m.frames.push_back(f);
  }
  for (int k = 0; k < 7 * n; ++k) {
    ImuSample s;
    s.timestamp_ns = int64_t(k) * 5000000;
    s.accel = Eigen::Vector3d(0, 0, 9.81);
    m.imu.push_back(s);
    BodyGroundTruth g;
    g.timestamp_ns = s.timestamp_ns;
    m.body_gt.push_back(g);
  }
  m.scenario_yaml = "name: w\n";
  m.scenario_name = "w";
  return m;
}

void WriteSequence(const fs::path& out, int n, bool force = false) {
  WriterOptions o;
  o.force = force;
  SequenceWriter w(out, o);
  const SequenceMeta m = MakeMeta(n);
  for (const auto& f : m.frames) {
    cv::Mat img(48, 64, CV_8UC1, cv::Scalar(int(f.index * 10)));
    w.AddImage(f.timestamp_ns, img);
  }
  w.Finish(m);
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Writer, SequenceReadsBackThroughSlamIo) {
  const fs::path out = TempRoot() / "seq";
  fs::remove_all(out);
  WriteSequence(out, 5);
  const Sequence seq = OpenSequence(out);
  EXPECT_EQ(seq.layout, "euroc");
  ASSERT_EQ(seq.frames.size(), 5u);
  const SequenceMeta m = MakeMeta(5);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(seq.frames[i].timestamp_ns, m.frames[i].timestamp_ns);
    const auto img = LoadImage(seq.frames[i]);
    ASSERT_TRUE(img.has_value());
    EXPECT_EQ(img->at<uint8_t>(3, 3), int(i * 10));
  }
  EXPECT_NEAR(seq.camera.fx, m.camera.fx, 1e-6);
  EXPECT_NEAR(seq.camera.cy, m.camera.cy, 1e-6);
  EXPECT_EQ(seq.camera.width, 64);
  EXPECT_NEAR(seq.fps, 30.0, 1e-9);
  ASSERT_TRUE(seq.groundtruth_tum.has_value());

  // Text formats.
  std::istringstream rgb(Slurp(out / "rgb.txt"));
  std::string line;
  for (int i = 0; i < 3; ++i) {
    std::getline(rgb, line);
    EXPECT_EQ(line[0], '#');
  }
  std::getline(rgb, line);
  EXPECT_EQ(line, "0.000000000 mav0/cam0/data/0000000000000000000.png");
  std::getline(rgb, line);
  EXPECT_EQ(line, "0.033333333 mav0/cam0/data/0000000000033333333.png");
  std::istringstream times(Slurp(out / "timestamps_ns.txt"));
  std::getline(times, line);
  std::getline(times, line);
  EXPECT_EQ(line, "0000000000033333333");
  EXPECT_TRUE(fs::exists(out / "mav0/cam0/data" / (line + ".png")));
  const std::string imu = Slurp(out / "mav0/imu0/data.csv");
  EXPECT_EQ(imu.rfind("#timestamp [ns],w_RS_S_x [rad s^-1]", 0), 0u);
  const std::string gt = Slurp(out / "mav0/state_groundtruth_estimate0/data.csv");
  EXPECT_NE(gt.find("\n0,0.000000000,0.000000000,0.000000000,1.000000000000,0.0"),
            std::string::npos);

  // calib.yaml: ORB-SLAM3 v1.0 keys with the types Settings.cc demands.
  cv::FileStorage fsr((out / "calib.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(fsr.isOpened());
  EXPECT_EQ(std::string(fsr["File.version"]), "1.0");
  EXPECT_EQ(std::string(fsr["Camera.type"]), "PinHole");
  EXPECT_TRUE(fsr["Camera1.fx"].isReal());
  EXPECT_NEAR(double(fsr["Camera1.fx"]), m.camera.fx, 1e-6);
  EXPECT_TRUE(fsr["Camera.fps"].isInt());
  EXPECT_EQ(int(fsr["Camera.fps"]), 30);
  EXPECT_TRUE(fsr["Camera.width"].isInt());
  EXPECT_EQ(int(fsr["ORBextractor.nFeatures"]), 1000);
  cv::Mat tbc;
  fsr["IMU.T_b_c1"] >> tbc;
  ASSERT_EQ(tbc.rows, 4);
  EXPECT_NEAR(tbc.at<float>(0, 3), 0.5, 1e-6);
  EXPECT_TRUE(fsr["IMU.Frequency"].isReal());

  // Manifest: sha256 of every file but itself.
  const nlohmann::json j = nlohmann::json::parse(Slurp(out / "manifest.json"));
  EXPECT_EQ(j["frames"], 5);
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), out).string();
    if (rel == "manifest.json") continue;
    ++files;
    ASSERT_TRUE(j["files"].contains(rel)) << rel;
    EXPECT_EQ(j["files"][rel], Sha256Hex(Slurp(e.path()))) << rel;
  }
  EXPECT_EQ(j["files"].size(), files);
  fs::remove_all(out);
}

TEST(Writer, RefusesExistingOutputUnlessForced) {
  const fs::path out = TempRoot() / "exists";
  fs::remove_all(out);
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "x";
  EXPECT_THROW(WriteSequence(out, 2), InputError);
  EXPECT_TRUE(fs::exists(out / "keep.txt"));
  WriteSequence(out, 2, true);
  EXPECT_FALSE(fs::exists(out / "keep.txt"));
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  fs::remove_all(out);
}

TEST(Writer, AbortLeavesNothingBehind) {
  const fs::path root = TempRoot() / "abort";
  fs::remove_all(root);
  fs::create_directories(root);
  {
    SequenceWriter w(root / "seq", WriterOptions{});
    w.AddImage(0, cv::Mat(8, 8, CV_8UC1, cv::Scalar(1)));
    EXPECT_TRUE(fs::exists(w.temp_dir()));
    EXPECT_FALSE(fs::exists(root / "seq"));
  }  // destroyed without Finish
  EXPECT_TRUE(fs::is_empty(root));
  fs::remove_all(root);
}

}  // namespace
}  // namespace abslam::sim
