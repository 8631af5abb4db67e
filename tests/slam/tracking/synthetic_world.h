// A synthetic world for tracking tests without rendering: 6000 points with stable descriptors
// around a corridor, a camera moving forward along it with a gentle yaw, and exact projections
// (plus small noise) as keypoints.
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"
#include "slam/map/frame.h"

namespace abslam::testing_world {

struct World {
  PinholeCamera camera;
  std::vector<Eigen::Vector3d> points;
  std::vector<cv::Mat> descriptors;
};

// n_points spread over z in [-5, z_max].
inline World MakeWorld(uint32_t seed, int n_points = 6000, double z_max = 60.0) {
  World w;
  w.camera = PinholeCamera::FromHfov(640, 480, 90.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-12.0, 12.0), uy(-4.0, 3.0), uz(-5.0, z_max);
  for (int i = 0; i < n_points; ++i) {
    Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    if (std::abs(p.x()) < 2.0) p.x() += p.x() < 0 ? -2.0 : 2.0;  // keep the corridor free
    w.points.push_back(p);
    cv::Mat d(1, 32, CV_8U);
    for (int b = 0; b < 32; ++b) d.at<uint8_t>(b) = static_cast<uint8_t>(rng() & 0xff);
    w.descriptors.push_back(d);
  }
  return w;
}

// Camera (optical frame: x right, y down, z forward) moving along z with a gentle yaw.
inline Rigid3d CamFromWorldAt(int k) {
  const double yaw = 0.004 * k;
  const Eigen::Matrix3d r_wc = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d c(0.6 * std::sin(0.05 * k), 0.0, 0.25 * k);
  return Rigid3d(r_wc, c).Inverse();
}

// Points seen up to max_depth; a point at octave_distance is detected at level 0.
inline void Observe(const World& w, const Rigid3d& cam_from_world, std::mt19937* rng,
                    std::vector<cv::KeyPoint>* kps, cv::Mat* desc, double max_depth = 80.0,
                    double octave_distance = 30.0) {
  std::normal_distribution<double> noise(0.0, 0.3);
  kps->clear();
  *desc = cv::Mat();
  for (size_t i = 0; i < w.points.size(); ++i) {
    const Eigen::Vector3d pc = cam_from_world * w.points[i];
    if (pc.z() < 0.5 || pc.z() > max_depth) continue;
    const Eigen::Vector2d uv =
        w.camera.ProjectUnchecked(pc) + Eigen::Vector2d(noise(*rng), noise(*rng));
    if (!w.camera.InImage(uv, 20)) continue;
    // Closer points look bigger: detected at coarser pyramid levels.
    const int octave = std::clamp(
        static_cast<int>(std::floor(std::log(octave_distance / pc.norm()) / std::log(1.2))), 0, 7);
    kps->emplace_back(cv::Point2f(uv.x(), uv.y()), 31.f, 0.f, 1.f, octave);
    desc->push_back(w.descriptors[i]);
  }
}

constexpr int64_t kFrameNs = 100000000;  // 10 fps

// The frame of view k (id `id`, timestamp k frames of kFrameNs), keypoint noise from `seed`.
inline Frame MakeFrame(const World& w, int k, EntityId id, uint32_t seed) {
  static const auto pyramid = ScalePyramid::Make(8, 1.2);
  std::mt19937 rng(seed);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  Observe(w, CamFromWorldAt(k), &rng, &kps, &desc);
  return Frame(id, int64_t(k) * kFrameNs, std::move(kps), std::move(desc), w.camera, pyramid,
               ImageBounds::Of(w.camera));
}

}  // namespace abslam::testing_world
