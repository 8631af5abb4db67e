#include "sim/shake/shake.h"

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>

#include "slam/io/sequence.h"
#include "slam/io/trajectory_io.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam {
namespace fs = std::filesystem;

void ShakeOptions::Check() const {
  vibration.Check();
  Require(std::isfinite(exposure_ms) && exposure_ms >= 0 && exposure_ms <= 200,
          "--exposure-ms: expected 0 to 200 ms");
  Require(subframes >= 0 && subframes <= 200, "shake subframes: expected 0 (auto) to 200");
}

int ShakeOptions::SubframeCount() const {
  if (subframes > 0) return subframes;
  if (exposure_ms <= 0) return 1;
  return std::min(21, 1 + static_cast<int>(std::ceil(exposure_ms)));
}

Eigen::Matrix3d RotationHomography(const PinholeCamera& in, const PinholeCamera& out,
                                   const Eigen::Matrix3d& cam_from_shaken) {
  return out.K() * cam_from_shaken.transpose() * in.K().inverse();
}

PinholeCamera CroppedCamera(const PinholeCamera& in, int margin_x, int margin_y) {
  PinholeCamera out = in;
  out.width = in.width - 2 * margin_x;
  out.height = in.height - 2 * margin_y;
  out.cx = in.cx - margin_x;
  out.cy = in.cy - margin_y;
  return out;
}

std::pair<int, int> CropMargins(const PinholeCamera& in,
                                const std::vector<Eigen::Matrix3d>& rotations) {
  int mx = 0, my = 0;
  const double w = in.width - 1, h = in.height - 1;
  for (;;) {
    Require(2 * mx < in.width - 16 && 2 * my < in.height - 16,
            "shake: the vibration is too large for this image (no crop keeps the warp edges out)");
    const PinholeCamera out = CroppedCamera(in, mx, my);
    bool grow_x = false, grow_y = false;
    const double eps = 1e-9;
    for (const auto& r : rotations) {
      // Output pixel -> input pixel: the inverse of the forward homography.
      const Eigen::Matrix3d in_from_out = in.K() * r * out.K().inverse();
      for (const double u : {0.0, out.width - 1.0}) {
        for (const double v : {0.0, out.height - 1.0}) {
          const Eigen::Vector3d p = in_from_out * Eigen::Vector3d(u, v, 1.0);
          const double x = p.x() / p.z(), y = p.y() / p.z();
          if (p.z() <= 0 || x < -eps || x > w + eps) grow_x = true;
          if (p.z() <= 0 || y < -eps || y > h + eps) grow_y = true;
        }
      }
      if (grow_x && grow_y) break;
    }
    if (!grow_x && !grow_y) return {mx, my};
    mx += grow_x;
    my += grow_y;
  }
}

cv::Mat RenderShaken(const cv::Mat& image, const PinholeCamera& in, const PinholeCamera& out,
                     const std::vector<Eigen::Matrix3d>& rotations) {
  Require(!rotations.empty(), "shake: no sub-frame rotations");
  cv::Mat sum = cv::Mat::zeros(out.height, out.width, CV_32FC(image.channels()));
  cv::Mat warped, warped_f;
  for (const auto& r : rotations) {
    cv::Mat h;
    cv::eigen2cv(RotationHomography(in, out, r), h);
    cv::warpPerspective(image, warped, h, cv::Size(out.width, out.height), cv::INTER_LINEAR,
                        cv::BORDER_REPLICATE);
    warped.convertTo(warped_f, CV_32F);
    sum += warped_f;
  }
  cv::Mat result;
  sum.convertTo(result, image.depth(), 1.0 / static_cast<double>(rotations.size()));
  return result;
}

namespace {

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// KITTI calib.txt: every "Pk:" 3x4 matrix P becomes T P with T the crop shift.
std::string RewriteKittiCalib(const std::string& text, int mx, int my, const fs::path& file) {
  std::istringstream in(text);
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) {
    if (line.size() > 2 && line[0] == 'P' && line.find(':') != std::string::npos) {
      const std::string key = line.substr(0, line.find(':'));
      std::istringstream nums(line.substr(line.find(':') + 1));
      std::vector<double> p;
      for (double v; nums >> v;) p.push_back(v);
      Require(p.size() == 12, file.string() + ": " + key + ": expected 12 numbers");
      for (int c = 0; c < 4; ++c) {
        p[c] -= mx * p[8 + c];
        p[4 + c] -= my * p[8 + c];
      }
      out << key << ":";
      for (double v : p) out << " " << Fmt("%.12e", v);
      out << "\n";
    } else {
      out << line << "\n";
    }
  }
  return out.str();
}

// Replaces the value of `key: value` lines (ORB-SLAM3 settings written by hand or by us).
std::string RewriteYamlValue(std::string text, const std::string& key, const std::string& value) {
  const std::regex line("(^|\\n)([ \\t]*" + std::regex_replace(key, std::regex("\\."), "\\.") +
                        "[ \\t]*:[ \\t]*)[^#\\n]*");
  return std::regex_replace(text, line, "$1$2" + value);
}

std::string RewriteSensorYaml(std::string text, const PinholeCamera& c) {
  text = std::regex_replace(text, std::regex("intrinsics:[ \\t]*\\[[^\\]]*\\]"),
                            "intrinsics: [" + Fmt("%.9g", c.fx) + ", " + Fmt("%.9g", c.fy) + ", " +
                                Fmt("%.9g", c.cx) + ", " + Fmt("%.9g", c.cy) + "]");
  return std::regex_replace(
      text, std::regex("resolution:[ \\t]*\\[[^\\]]*\\]"),
      "resolution: [" + std::to_string(c.width) + ", " + std::to_string(c.height) + "]");
}

std::string SettingsYaml(const PinholeCamera& c, double fps, bool rgb) {
  std::ostringstream s;
  s << "%YAML:1.0\n# Written by abslam shake: the cropped, shaken camera.\nFile.version: \"1.0\"\n"
    << "Camera.type: \"PinHole\"\n"
    << "Camera1.fx: " << Fmt("%.9f", c.fx) << "\nCamera1.fy: " << Fmt("%.9f", c.fy)
    << "\nCamera1.cx: " << Fmt("%.9f", c.cx) << "\nCamera1.cy: " << Fmt("%.9f", c.cy)
    << "\nCamera1.k1: 0.0\nCamera1.k2: 0.0\nCamera1.p1: 0.0\nCamera1.p2: 0.0\n"
    << "Camera.width: " << c.width << "\nCamera.height: " << c.height
    << "\nCamera.fps: " << Fmt("%.6f", fps) << "\nCamera.RGB: " << (rgb ? 1 : 0) << "\n";
  return s.str();
}

std::string RewriteSettings(std::string text, const PinholeCamera& c) {
  for (const char* prefix : {"Camera1.", "Camera."}) {
    text = RewriteYamlValue(text, std::string(prefix) + "cx", Fmt("%.9f", c.cx));
    text = RewriteYamlValue(text, std::string(prefix) + "cy", Fmt("%.9f", c.cy));
  }
  text = RewriteYamlValue(text, "Camera.width", std::to_string(c.width));
  return RewriteYamlValue(text, "Camera.height", std::to_string(c.height));
}

std::string KittiPoses(const std::vector<StampedPose>& poses) {
  std::ostringstream s;
  for (const auto& p : poses) {
    const Eigen::Matrix<double, 3, 4> m = p.world_from_cam.ToMatrix3x4();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) s << (r || c ? " " : "") << Fmt("%.9e", m(r, c));
    }
    s << "\n";
  }
  return s.str();
}

void CopyIfPresent(const fs::path& from_root, const fs::path& to_root, const char* rel) {
  if (!fs::is_regular_file(from_root / rel)) return;
  fs::create_directories((to_root / rel).parent_path());
  fs::copy_file(from_root / rel, to_root / rel, fs::copy_options::overwrite_existing);
}

fs::path RelativeImagePath(const Sequence& seq, const fs::path& image) {
  const fs::path root = fs::absolute(seq.root).lexically_normal();
  const fs::path rel = fs::absolute(image).lexically_normal().lexically_relative(root);
  Require(!rel.empty() && *rel.begin() != "..",
          image.string() +
              ": image outside the sequence folder; shake keeps the layout only inside it");
  return rel;
}

}  // namespace

ShakeSummary ShakeSequence(const fs::path& in_dir, const fs::path& out_dir, const ShakeOptions& o) {
  o.Check();
  const Sequence seq = OpenSequence(in_dir);
  Require(!seq.frames.empty(), in_dir.string() + ": no frames");
  const fs::path gt_path = seq.groundtruth_tum.value_or(in_dir / "groundtruth.txt");
  Require(fs::is_regular_file(gt_path),
          gt_path.string() + ": missing (shake needs TUM ground truth)");
  Require(!seq.camera.HasDistortion(),
          in_dir.string() + ": distorted camera; shake needs undistorted (rectified) images");
  const std::vector<StampedPose> gt = ReadTumTrajectory(gt_path);
  Require(!gt.empty(), gt_path.string() + ": no poses");
  PinholeCamera cam = seq.camera;
  const std::optional<cv::Mat> first = LoadImage(seq.frames.front());
  Require(first.has_value(),
          seq.frames.front().image_path.string() + ": cannot read the first image");
  cam.width = first->cols;
  cam.height = first->rows;
  // Vibration over the span of the frames and their exposures.
  const int n_sub = o.SubframeCount();
  const double half_s = 0.5e-3 * o.exposure_ms;
  const double t0 = seq.frames.front().timestamp_ns * 1e-9,
               t1 = seq.frames.back().timestamp_ns * 1e-9;
  const Vibration vib(o.vibration, t0 - half_s, t1 + half_s);
  std::vector<std::vector<Eigen::Matrix3d>> rotations(seq.frames.size());
  std::vector<Eigen::Matrix3d> all;
  ShakeSummary summary;
  for (size_t i = 0; i < seq.frames.size(); ++i) {
    const double t = seq.frames[i].timestamp_ns * 1e-9;
    for (int k = 0; k < n_sub; ++k) {
      const double dt =
          n_sub == 1 ? 0.0 : (static_cast<double>(k) / (n_sub - 1) - 0.5) * 2.0 * half_s;
      rotations[i].push_back(vib.CamFromShaken(t + dt));
      all.push_back(rotations[i].back());
    }
    const Eigen::Vector3d a = vib.AnglesRad(t).cwiseAbs() * 180.0 / M_PI;
    summary.peak_pitch_deg = std::max(summary.peak_pitch_deg, a.x());
    summary.peak_yaw_deg = std::max(summary.peak_yaw_deg, a.y());
    summary.peak_roll_deg = std::max(summary.peak_roll_deg, a.z());
  }
  std::tie(summary.margin_x, summary.margin_y) = CropMargins(cam, all);
  summary.camera_out = CroppedCamera(cam, summary.margin_x, summary.margin_y);
  summary.layout = seq.layout;
  summary.frames = static_cast<int>(seq.frames.size());
  const PinholeCamera& out_cam = summary.camera_out;
  spdlog::info("shake: {} frames ({}), {:.2f} deg peak pitch, crop {} x {} px -> {}x{}",
               summary.frames, seq.layout, summary.peak_pitch_deg, summary.margin_x,
               summary.margin_y, out_cam.width, out_cam.height);
  // Ground truth: the same optical centre, the orientation composed with the vibration.
  std::vector<StampedPose> gt_out = gt;
  for (auto& p : gt_out) {
    p.world_from_cam = p.world_from_cam *
                       Rigid3d(vib.CamFromShaken(p.timestamp_ns * 1e-9), Eigen::Vector3d::Zero());
  }
  WriteAtomicWith(out_dir, [&](const fs::path& tmp) {
    fs::create_directories(tmp);
    for (size_t i = 0; i < seq.frames.size(); ++i) {
      const std::optional<cv::Mat> image = i == 0 ? first : LoadImage(seq.frames[i]);
      Require(image.has_value(), seq.frames[i].image_path.string() + ": unreadable image");
      const fs::path rel = RelativeImagePath(seq, seq.frames[i].image_path);
      fs::create_directories((tmp / rel).parent_path());
      Require(cv::imwrite((tmp / rel).string(), RenderShaken(*image, cam, out_cam, rotations[i])),
              (out_dir / rel).string() + ": cannot write image");
    }
    for (const char* f : {"times.txt", "rgb.txt", "timestamps_ns.txt", "mav0/cam0/data.csv"}) {
      CopyIfPresent(seq.root, tmp, f);
    }
    if (fs::is_regular_file(seq.root / "calib.txt")) {
      WriteFileAtomic(tmp / "calib.txt",
                      RewriteKittiCalib(ReadFileToString(seq.root / "calib.txt"), summary.margin_x,
                                        summary.margin_y, seq.root / "calib.txt"));
    }
    if (fs::is_regular_file(seq.root / "mav0/cam0/sensor.yaml")) {
      WriteFileAtomic(
          tmp / "mav0/cam0/sensor.yaml",
          RewriteSensorYaml(ReadFileToString(seq.root / "mav0/cam0/sensor.yaml"), out_cam));
    }
    if (fs::is_regular_file(seq.root / "calib.yaml")) {
      WriteFileAtomic(tmp / "calib.yaml",
                      RewriteSettings(ReadFileToString(seq.root / "calib.yaml"), out_cam));
    } else if (seq.layout == "tum") {
      WriteFileAtomic(tmp / "calib.yaml", SettingsYaml(out_cam, seq.fps, seq.rgb));
    }
    WriteTumTrajectory(tmp / "groundtruth.txt", gt_out);
    if (fs::is_regular_file(seq.root / "poses.txt"))
      WriteFileAtomic(tmp / "poses.txt", KittiPoses(gt_out));
    nlohmann::json info = {{"tool", "abslam shake"},
                           {"source", fs::absolute(in_dir).lexically_normal().string()},
                           {"layout", seq.layout},
                           {"amp_deg", o.vibration.amplitude_deg},
                           {"seed", o.vibration.seed},
                           {"exposure_ms", o.exposure_ms},
                           {"subframes", n_sub},
                           {"frames", summary.frames},
                           {"margin_px", {summary.margin_x, summary.margin_y}},
                           {"camera",
                            {{"fx", out_cam.fx},
                             {"fy", out_cam.fy},
                             {"cx", out_cam.cx},
                             {"cy", out_cam.cy},
                             {"width", out_cam.width},
                             {"height", out_cam.height}}},
                           {"peak_deg",
                            {{"pitch", summary.peak_pitch_deg},
                             {"yaw", summary.peak_yaw_deg},
                             {"roll", summary.peak_roll_deg}}}};
    for (int axis = 0; axis < 3; ++axis) {
      nlohmann::json comps = nlohmann::json::array();
      for (const auto& c : vib.components(axis))
        comps.push_back({c.freq_hz, c.phase_rad, c.weight});
      info["components_hz_phase_weight"][axis == 0 ? "pitch" : axis == 1 ? "yaw" : "roll"] = comps;
    }
    WriteFileAtomic(tmp / "shake.json", info.dump(2) + "\n");
    if (fs::is_regular_file(seq.root / "manifest.json")) {
      WriteFileAtomic(
          tmp / "manifest.json",
          nlohmann::json({{"generator", "abslam shake"}, {"frames", summary.frames}}).dump(2) +
              "\n");
    }
  });
  return summary;
}

}  // namespace abslam
