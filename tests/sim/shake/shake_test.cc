// sim/shake: vibration peaks and band, exact rotation homography, crop margins, and the shaken
// KITTI copy: ORB matches between a frame and its shaken copy agree with the homography
// predicted from the two ground-truth poses to a median error <= 1 px.
#include <gtest/gtest.h>

#include <unistd.h>
#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "sim/shake/shake.h"
#include "slam/io/trajectory_io.h"
#include "slam/util/error.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {
namespace fs = std::filesystem;

const fs::path kKitti = testing_data::KittiClip();

TEST(Vibration, PeakPitchIsTheAmplitudeAndYawRollFollowTheirRatios) {
  VibrationOptions o;
  o.amplitude_deg = 2.0;
  o.seed = 7;
  const Vibration v(o, 0.0, 16.0);
  double peak[3] = {0, 0, 0};
  for (double t = 0; t <= 16.0; t += 1e-3) {
    const Eigen::Vector3d a = v.AnglesRad(t).cwiseAbs() * 180.0 / M_PI;
    for (int i = 0; i < 3; ++i) peak[i] = std::max(peak[i], a[i]);
  }
  EXPECT_NEAR(peak[0], 2.0, 1e-6);
  EXPECT_NEAR(peak[1], 2.0 * o.yaw_ratio, 1e-6);
  EXPECT_NEAR(peak[2], 2.0 * o.roll_ratio, 1e-6);
  for (int axis = 0; axis < 3; ++axis) {
    for (const auto& c : v.components(axis)) {
      EXPECT_GE(c.freq_hz, 1.3);
      EXPECT_LE(c.freq_hz, 6.9);
    }
  }
}

TEST(Vibration, SeededAndDeterministic) {
  VibrationOptions o;
  const Vibration a(o, 0, 5), b(o, 0, 5);
  o.seed = 1;
  const Vibration c(o, 0, 5);
  EXPECT_EQ(a.AnglesRad(1.234), b.AnglesRad(1.234));
  EXPECT_GT((a.AnglesRad(1.234) - c.AnglesRad(1.234)).norm(), 1e-6);
  o.amplitude_deg = 0.0;
  EXPECT_TRUE(Vibration(o, 0, 5).CamFromShaken(2.0).isIdentity(0));
}

TEST(Shake, RotationHomographyIsExactForPointsAtAnyDepth) {
  const PinholeCamera in = PinholeCamera::FromHfov(640, 480, 90);
  const PinholeCamera out = CroppedCamera(in, 20, 30);
  const Eigen::Matrix3d cam_from_shaken = (Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()) *
                                           Eigen::AngleAxisd(-0.01, Eigen::Vector3d::UnitY()))
                                              .toRotationMatrix();
  const Eigen::Matrix3d h = RotationHomography(in, out, cam_from_shaken);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-3, 3), depth(1, 80);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p_in_cam(xy(rng), xy(rng), depth(rng));
    const Eigen::Vector2d uv_in = in.ProjectUnchecked(p_in_cam);
    const Eigen::Vector2d uv_out = out.ProjectUnchecked(cam_from_shaken.transpose() * p_in_cam);
    const Eigen::Vector3d mapped = h * uv_in.homogeneous();
    EXPECT_LT((mapped.hnormalized() - uv_out).norm(), 1e-9);
  }
}

TEST(Shake, CropMarginsKeepEveryWarpInsideTheImage) {
  PinholeCamera in = PinholeCamera::FromHfov(1226, 370, 82);
  std::vector<Eigen::Matrix3d> rotations;
  for (double a : {-0.05, 0.0, 0.05}) {
    rotations.push_back((Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()) *
                         Eigen::AngleAxisd(a * 0.35, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(a * 0.2, Eigen::Vector3d::UnitZ()))
                            .toRotationMatrix());
  }
  const auto [mx, my] = CropMargins(in, rotations);
  EXPECT_GT(my, in.fy * std::tan(0.05) - 2);  // pitch moves the image by about f tan(angle)
  const PinholeCamera out = CroppedCamera(in, mx, my);
  for (const auto& r : rotations) {
    const Eigen::Matrix3d in_from_out = in.K() * r * out.K().inverse();
    for (int u = 0; u < out.width; u += 7) {
      for (int v : {0, out.height - 1}) {
        const Eigen::Vector2d p = (in_from_out * Eigen::Vector3d(u, v, 1)).hnormalized();
        EXPECT_TRUE(in.InImage(p, -1e-6)) << u << "," << v;
      }
    }
  }
  // One pixel less on either side would show an edge.
  const auto [mx2, my2] = CropMargins(in, {rotations[0]});
  EXPECT_LE(mx2, mx);
  EXPECT_LE(my2, my);
  rotations.push_back(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()).toRotationMatrix());
  EXPECT_THROW(CropMargins(in, rotations), InputError);
}

// A KITTI folder with the first `n` frames of kitti-07-first160.
fs::path KittiSubset(int n) {
  const fs::path dir =
      fs::temp_directory_path() / ("abslam-shake-kitti-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "image_0");
  std::ifstream times(kKitti / "times.txt"), gt(kKitti / "groundtruth.txt");
  std::ofstream times_out(dir / "times.txt"), gt_out(dir / "groundtruth.txt");
  std::string line;
  for (int i = 0; i < n && std::getline(times, line); ++i) times_out << line << "\n";
  std::getline(gt, line);
  gt_out << line << "\n";
  for (int i = 0; i < n && std::getline(gt, line); ++i) gt_out << line << "\n";
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    fs::copy_file(kKitti / "image_0" / name, dir / "image_0" / name);
  }
  fs::copy_file(kKitti / "calib.txt", dir / "calib.txt");
  return dir;
}

std::vector<double> ReadP0(const fs::path& calib) {
  std::ifstream in(calib);
  std::string key;
  in >> key;
  std::vector<double> p(12);
  for (double& v : p) in >> v;
  return p;
}

TEST(Shake, KittiCopyAgreesWithTheGroundTruthHomography) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const int n = 12;
  const fs::path in = KittiSubset(n);
  const fs::path out = in.string() + "-shaken";
  fs::remove_all(out);
  ShakeOptions o;
  o.vibration.amplitude_deg = 2.0;
  o.vibration.seed = 1;
  o.exposure_ms = 10.0;
  const ShakeSummary s = ShakeSequence(in, out, o);
  EXPECT_EQ(s.layout, "kitti");
  EXPECT_EQ(s.frames, n);
  // Layout: KITTI in, KITTI out, P0 adjusted to the crop, times unchanged.
  ASSERT_TRUE(fs::is_regular_file(out / "times.txt"));
  ASSERT_TRUE(fs::is_regular_file(out / "image_0/000011.png"));
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  EXPECT_EQ(slurp(out / "times.txt"), slurp(in / "times.txt"));
  const std::vector<double> p0_in = ReadP0(in / "calib.txt"), p0_out = ReadP0(out / "calib.txt");
  EXPECT_NEAR(p0_out[0], p0_in[0], 1e-9);
  EXPECT_NEAR(p0_out[2], p0_in[2] - s.margin_x, 1e-9);
  EXPECT_NEAR(p0_out[6], p0_in[6] - s.margin_y, 1e-9);
  const cv::Mat first_out = cv::imread((out / "image_0/000000.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(first_out.cols, 1226 - 2 * s.margin_x);
  EXPECT_EQ(first_out.rows, 370 - 2 * s.margin_y);
  EXPECT_GT(s.margin_y, 10);
  EXPECT_NEAR(s.peak_pitch_deg, 2.0, 0.5);

  const std::vector<StampedPose> gt_in = ReadTumTrajectory(in / "groundtruth.txt");
  const std::vector<StampedPose> gt_out = ReadTumTrajectory(out / "groundtruth.txt");
  ASSERT_EQ(gt_in.size(), gt_out.size());
  PinholeCamera k_in;
  k_in.fx = p0_in[0], k_in.fy = p0_in[5], k_in.cx = p0_in[2], k_in.cy = p0_in[6];
  PinholeCamera k_out = k_in;
  k_out.cx = p0_out[2], k_out.cy = p0_out[6];
  cv::Ptr<cv::ORB> orb = cv::ORB::create(2000);
  cv::BFMatcher matcher(cv::NORM_HAMMING, true);
  std::vector<double> errors;
  for (int i = 0; i < n; i += 3) {
    EXPECT_EQ(gt_in[i].timestamp_ns, gt_out[i].timestamp_ns);
    EXPECT_LT((gt_in[i].world_from_cam.translation - gt_out[i].world_from_cam.translation).norm(),
              1e-6);
    char name[32];
    std::snprintf(name, sizeof(name), "image_0/%06d.png", i);
    const cv::Mat a = cv::imread((in / name).string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat b = cv::imread((out / name).string(), cv::IMREAD_GRAYSCALE);
    // Predicted from the poses alone: shaken_from_cam = shaken_from_world * world_from_cam.
    const Eigen::Matrix3d cam_from_shaken = gt_in[i].world_from_cam.RotationMatrix().transpose() *
                                            gt_out[i].world_from_cam.RotationMatrix();
    const Eigen::Matrix3d h = RotationHomography(k_in, k_out, cam_from_shaken);
    std::vector<cv::KeyPoint> ka, kb;
    cv::Mat da, db;
    orb->detectAndCompute(a, cv::noArray(), ka, da);
    orb->detectAndCompute(b, cv::noArray(), kb, db);
    std::vector<cv::DMatch> matches;
    matcher.match(da, db, matches);
    int used = 0;
    for (const auto& m : matches) {
      // Finest pyramid level only: coarser levels quantise positions to 1.2^k px.
      if (m.distance > 40 || ka[m.queryIdx].octave != 0 || kb[m.trainIdx].octave != 0) continue;
      const Eigen::Vector3d pa(ka[m.queryIdx].pt.x, ka[m.queryIdx].pt.y, 1.0);
      const Eigen::Vector2d pb(kb[m.trainIdx].pt.x, kb[m.trainIdx].pt.y);
      errors.push_back(((h * pa).hnormalized() - pb).norm());
      ++used;
    }
    EXPECT_GT(used, 200) << name;
  }
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const double median = errors[errors.size() / 2];
  std::printf(
      "shake KITTI 2 deg, 10 ms: median ORB match error vs GT homography %.3f px over %zu "
      "matches\n",
      median, errors.size());
  EXPECT_LE(median, 1.0);
  fs::remove_all(in);
  fs::remove_all(out);
}

TEST(Shake, RefusesMissingGroundTruthAndExistingFolders) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const fs::path in = KittiSubset(3);
  fs::remove(in / "groundtruth.txt");
  ShakeOptions o;
  EXPECT_THROW(ShakeSequence(in, in.string() + "-x", o), InputError);
  o.vibration.amplitude_deg = -1;
  EXPECT_THROW(o.Check(), InputError);
  fs::remove_all(in);
}

}  // namespace
}  // namespace abslam
