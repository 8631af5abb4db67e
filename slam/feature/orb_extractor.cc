#include "slam/feature/orb_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "slam/feature/brief_pattern.h"
#include "slam/feature/quadtree.h"
#include "slam/util/error.h"
#include "slam/util/popcount.h"

namespace abslam {

namespace {

constexpr int kPatchSize = 31;
constexpr int kHalfPatch = 15;
// Keypoints lie at least this far from a level's edge (ORB-SLAM's EDGE_THRESHOLD).
constexpr int kEdge = 19;
// FAST runs in [kEdge - 3, size - kEdge + 3): its own 3-pixel margin keeps corners >= kEdge.
constexpr int kFastBorder = kEdge - 3;
constexpr int kCellSize = 35;
// The blurred image used for descriptors is padded so that steered pairs never leave it.
constexpr int kPad = kEdge;

// Half-widths of the circular orientation patch per row offset: u^2 + v^2 <= 15^2 + 15, which
// is symmetric under 90-degree rotations (u and v swap).
std::array<int, kHalfPatch + 1> MakeUmax() {
  std::array<int, kHalfPatch + 1> umax{};
  const int r2 = kHalfPatch * kHalfPatch + kHalfPatch;
  for (int v = 0; v <= kHalfPatch; ++v) {
    int u = 0;
    while ((u + 1) * (u + 1) + v * v <= r2) ++u;
    umax[v] = u;
  }
  return umax;
}

// Intensity-centroid angle in degrees [0, 360) at integer pixel (x, y) of `image`.
float IntensityCentroidAngle(const cv::Mat& image, int x, int y,
                             const std::array<int, kHalfPatch + 1>& umax) {
  const uint8_t* center = image.ptr<uint8_t>(y) + x;
  const int step = static_cast<int>(image.step1());
  int m10 = 0, m01 = 0;
  for (int u = -umax[0]; u <= umax[0]; ++u) m10 += u * center[u];
  for (int v = 1; v <= kHalfPatch; ++v) {
    const uint8_t* below = center + v * step;
    const uint8_t* above = center - v * step;
    int sum_diff = 0;
    for (int u = -umax[v]; u <= umax[v]; ++u) {
      const int plus = below[u], minus = above[u];
      m10 += u * (plus + minus);
      sum_diff += plus - minus;
    }
    m01 += v * sum_diff;
  }
  float angle = static_cast<float>(std::atan2(static_cast<double>(m01), static_cast<double>(m10)) *
                                   180.0 / M_PI);
  if (angle < 0.0f) angle += 360.0f;
  if (angle >= 360.0f) angle = 0.0f;
  return angle;
}

// Steered BRIEF: the pattern rotated by the keypoint angle, sampled on the blurred level image.
void SteeredBrief(const uint8_t* center, int step, float angle_deg, uint8_t* descriptor) {
  const auto& pattern = BriefPattern();
  const double a = angle_deg * M_PI / 180.0;
  const float c = static_cast<float>(std::cos(a)), s = static_cast<float>(std::sin(a));
  auto sample = [&](int px, int py) {
    const int col = cvRound(px * c - py * s);
    const int row = cvRound(px * s + py * c);
    return center[row * step + col];
  };
  for (int byte = 0; byte < kBriefBits / 8; ++byte) {
    uint8_t value = 0;
    for (int bit = 0; bit < 8; ++bit) {
      const BriefPair& p = pattern[byte * 8 + bit];
      value |= static_cast<uint8_t>((sample(p.x0, p.y0) < sample(p.x1, p.y1)) << bit);
    }
    descriptor[byte] = value;
  }
}

// FAST corners of one level in [kEdge, size - kEdge), threshold `ini_th` everywhere and
// `min_th` in the ~35-px cells where the first pass found nothing. Level pixel coordinates.
std::vector<cv::KeyPoint> DetectFastPerCell(const cv::Mat& level, int ini_th, int min_th) {
  const int min_x = kFastBorder, max_x = level.cols - kFastBorder;
  const int min_y = kFastBorder, max_y = level.rows - kFastBorder;
  std::vector<cv::KeyPoint> corners;
  cv::FAST(level(cv::Range(min_y, max_y), cv::Range(min_x, max_x)), corners, ini_th, true);
  for (cv::KeyPoint& kp : corners) kp.pt += cv::Point2f(min_x, min_y);

  const int width = max_x - min_x, height = max_y - min_y;
  const int n_cols = std::max(1, width / kCellSize), n_rows = std::max(1, height / kCellSize);
  const int cell_w = (width + n_cols - 1) / n_cols, cell_h = (height + n_rows - 1) / n_rows;
  // Cell (i, j) owns the corners in [min + 3 + j*cell, min + 3 + (j+1)*cell).
  std::vector<int> count(n_rows * n_cols, 0);
  for (const cv::KeyPoint& kp : corners) {
    const int j = std::min(n_cols - 1, (static_cast<int>(kp.pt.x) - kEdge) / cell_w);
    const int i = std::min(n_rows - 1, (static_cast<int>(kp.pt.y) - kEdge) / cell_h);
    ++count[i * n_cols + j];
  }
  std::vector<cv::KeyPoint> weak;
  for (int i = 0; i < n_rows; ++i) {
    const int y0 = min_y + i * cell_h, y1 = std::min(y0 + cell_h + 6, max_y);
    if (y1 - y0 < 7) continue;
    for (int j = 0; j < n_cols; ++j) {
      if (count[i * n_cols + j] > 0) continue;
      const int x0 = min_x + j * cell_w, x1 = std::min(x0 + cell_w + 6, max_x);
      if (x1 - x0 < 7) continue;
      weak.clear();
      cv::FAST(level(cv::Range(y0, y1), cv::Range(x0, x1)), weak, min_th, true);
      for (cv::KeyPoint& kp : weak) {
        kp.pt += cv::Point2f(x0, y0);
        corners.push_back(kp);
      }
    }
  }
  return corners;
}

}  // namespace

void OrbExtractorOptions::Check() const {
  Require(n_features >= 1 && n_features <= 200000,
          "ORB extractor: n_features must be in [1, 200000], got " + std::to_string(n_features));
  Require(scale_factor > 1.0 && scale_factor <= 4.0,
          "ORB extractor: scale_factor must be in (1, 4], got " + std::to_string(scale_factor));
  Require(n_levels >= 1 && n_levels <= 32,
          "ORB extractor: n_levels must be in [1, 32], got " + std::to_string(n_levels));
  Require(ini_th_fast >= 1 && ini_th_fast <= 254,
          "ORB extractor: ini_th_fast must be in [1, 254], got " + std::to_string(ini_th_fast));
  Require(min_th_fast >= 1 && min_th_fast <= 254,
          "ORB extractor: min_th_fast must be in [1, 254], got " + std::to_string(min_th_fast));
}

OrbExtractor::OrbExtractor(const OrbExtractorOptions& options) : options_(options) {
  options_.Check();
  const int n_levels = options_.n_levels;
  scale_factors_.resize(n_levels);
  level_sigma2_.resize(n_levels);
  inv_level_sigma2_.resize(n_levels);
  double scale = 1.0;
  for (int l = 0; l < n_levels; ++l) {
    scale_factors_[l] = static_cast<float>(scale);
    level_sigma2_[l] = static_cast<float>(scale * scale);
    inv_level_sigma2_[l] = 1.0f / level_sigma2_[l];
    scale *= options_.scale_factor;
  }
  // Geometric series: level l gets n0 / s^l, n0 = N (1 - 1/s) / (1 - (1/s)^L); the last level
  // takes what the rounding left.
  features_per_level_.resize(n_levels);
  const double factor = 1.0 / options_.scale_factor;
  double desired = options_.n_features * (1.0 - factor) / (1.0 - std::pow(factor, n_levels));
  int sum = 0;
  for (int l = 0; l < n_levels - 1; ++l) {
    features_per_level_[l] = static_cast<int>(std::lround(desired));
    sum += features_per_level_[l];
    desired *= factor;
  }
  features_per_level_[n_levels - 1] = std::max(options_.n_features - sum, 0);
}

void OrbExtractor::BuildPyramid(const cv::Mat& grey) {
  // Fresh buffers every frame: callers may keep the previous frame's pyramid (optical flow).
  pyramid_.assign(options_.n_levels, cv::Mat());
  pyramid_[0] = grey;
  for (int l = 1; l < options_.n_levels; ++l) {
    const cv::Size size(static_cast<int>(std::lround(grey.cols / scale_factors_[l])),
                        static_cast<int>(std::lround(grey.rows / scale_factors_[l])));
    if (size.width < 1 || size.height < 1) {
      pyramid_.resize(l);
      break;
    }
    cv::resize(pyramid_[l - 1], pyramid_[l], size, 0, 0, cv::INTER_LINEAR);
  }
}

void OrbExtractor::Extract(const cv::Mat& grey, std::vector<cv::KeyPoint>* keypoints,
                           cv::Mat* descriptors) {
  keypoints->clear();
  *descriptors = cv::Mat();
  pyramid_.clear();
  if (grey.empty()) return;
  Require(grey.type() == CV_8UC1, "OrbExtractor::Extract: expected an 8-bit grey image");
  BuildPyramid(grey);

  static const std::array<int, kHalfPatch + 1> umax = MakeUmax();
  std::vector<std::vector<cv::KeyPoint>> per_level(pyramid_.size());
  int total = 0;
  for (size_t l = 0; l < pyramid_.size(); ++l) {
    const cv::Mat& level = pyramid_[l];
    // Too small for the FAST margin plus one cell's worth of corners.
    if (level.cols < 2 * kEdge + 8 || level.rows < 2 * kEdge + 8) continue;
    std::vector<cv::KeyPoint> corners =
        DetectFastPerCell(level, options_.ini_th_fast, options_.min_th_fast);
    std::vector<cv::KeyPoint> kept =
        DistributeQuadtree(corners, kFastBorder, level.cols - kFastBorder, kFastBorder,
                           level.rows - kFastBorder, features_per_level_[l]);
    for (cv::KeyPoint& kp : kept) {
      kp.angle = IntensityCentroidAngle(level, cvRound(kp.pt.x), cvRound(kp.pt.y), umax);
      kp.octave = static_cast<int>(l);
      kp.size = kPatchSize * scale_factors_[l];
    }
    total += static_cast<int>(kept.size());
    per_level[l] = std::move(kept);
  }

  descriptors->create(total, kBriefBits / 8, CV_8U);
  keypoints->reserve(total);
  int row = 0;
  for (size_t l = 0; l < pyramid_.size(); ++l) {
    if (per_level[l].empty()) continue;
    const cv::Mat& level = pyramid_[l];
    cv::Mat& blurred = blurred_padded_;
    cv::copyMakeBorder(level, blurred, kPad, kPad, kPad, kPad, cv::BORDER_REFLECT_101);
    cv::GaussianBlur(blurred, blurred, cv::Size(7, 7), 2.0, 2.0, cv::BORDER_REFLECT_101);
    const int step = static_cast<int>(blurred.step1());
    for (cv::KeyPoint& kp : per_level[l]) {
      const int x = cvRound(kp.pt.x), y = cvRound(kp.pt.y);
      SteeredBrief(blurred.ptr<uint8_t>(y + kPad) + x + kPad, step, kp.angle,
                   descriptors->ptr<uint8_t>(row++));
      if (l > 0) kp.pt = LevelToInput(kp.pt, static_cast<int>(l));
      keypoints->push_back(kp);
    }
  }
}

cv::Point2f OrbExtractor::LevelToInput(const cv::Point2f& p_in_level, int level) const {
  if (level <= 0 || level >= static_cast<int>(pyramid_.size())) return p_in_level;
  const float sx = static_cast<float>(pyramid_[0].cols) / pyramid_[level].cols;
  const float sy = static_cast<float>(pyramid_[0].rows) / pyramid_[level].rows;
  return {(p_in_level.x + 0.5f) * sx - 0.5f, (p_in_level.y + 0.5f) * sy - 0.5f};
}

cv::Point2f OrbExtractor::InputToLevel(const cv::Point2f& p_in_input, int level) const {
  if (level <= 0 || level >= static_cast<int>(pyramid_.size())) return p_in_input;
  const float sx = static_cast<float>(pyramid_[level].cols) / pyramid_[0].cols;
  const float sy = static_cast<float>(pyramid_[level].rows) / pyramid_[0].rows;
  return {(p_in_input.x + 0.5f) * sx - 0.5f, (p_in_input.y + 0.5f) * sy - 0.5f};
}

int DescriptorDistance(const uint8_t* a, const uint8_t* b) {
  int distance = 0;
  for (int i = 0; i < kBriefBits / 8; i += 8) {
    uint64_t wa, wb;
    std::memcpy(&wa, a + i, 8);
    std::memcpy(&wb, b + i, 8);
    distance += Popcount64(wa ^ wb);
  }
  return distance;
}

}  // namespace abslam
