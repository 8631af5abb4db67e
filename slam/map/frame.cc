#include "slam/map/frame.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace abslam {

namespace {

// First and last grid cell (of n) whose rounded span meets [v, ...) and (..., v]: cell k covers
// [min + (k - 0.5) / inv, min + (k + 0.5) / inv). Infinite bounds give the whole range; results
// outside [0, n - 1] make the caller's loop empty.
int FirstCell(double v, double min, double inv, int n) {
  if (!(v > -1e300)) return 0;
  return std::clamp(static_cast<int>(std::floor(std::max(-1.0, (v - min) * inv + 0.5))), 0, n);
}
int LastCell(double v, double min, double inv, int n) {
  if (!(v < 1e300)) return n - 1;
  const double k = std::floor(std::min(static_cast<double>(n), (v - min) * inv + 0.5));
  return std::clamp(static_cast<int>(k), -1, n - 1);
}

}  // namespace

std::shared_ptr<const ScalePyramid> ScalePyramid::Make(int n_levels, double scale_factor) {
  auto p = std::make_shared<ScalePyramid>();
  p->n_levels = n_levels;
  p->scale_factor = scale_factor;
  p->log_scale_factor = std::log(scale_factor);
  double s = 1.0;
  for (int i = 0; i < n_levels; ++i) {
    p->scale.push_back(s);
    p->inv_scale.push_back(1.0 / s);
    p->sigma2.push_back(s * s);
    p->inv_sigma2.push_back(1.0 / (s * s));
    s *= scale_factor;
  }
  return p;
}

int ScalePyramid::PredictLevel(double distance, double max_distance) const {
  const double ratio = max_distance / std::max(distance, 1e-12);
  int level = static_cast<int>(std::ceil(std::log(ratio) / log_scale_factor));
  return std::clamp(level, 0, n_levels - 1);
}

ImageBounds ImageBounds::Of(const PinholeCamera& camera) {
  ImageBounds b;
  if (!camera.HasDistortion()) {
    b.max_x = camera.width;
    b.max_y = camera.height;
    return b;
  }
  const Eigen::Vector2d c00 = camera.Undistort({0, 0});
  const Eigen::Vector2d c10 = camera.Undistort({double(camera.width), 0});
  const Eigen::Vector2d c01 = camera.Undistort({0, double(camera.height)});
  const Eigen::Vector2d c11 = camera.Undistort({double(camera.width), double(camera.height)});
  b.min_x = std::min(c00.x(), c01.x());
  b.max_x = std::max(c10.x(), c11.x());
  b.min_y = std::min(c00.y(), c10.y());
  b.max_y = std::max(c01.y(), c11.y());
  return b;
}

void FeatureGrid::Build(const std::vector<cv::KeyPoint>& keypoints_un, const ImageBounds& bounds) {
  bounds_ = bounds;
  inv_cell_w_ = kGridCols / std::max(1e-9, bounds.max_x - bounds.min_x);
  inv_cell_h_ = kGridRows / std::max(1e-9, bounds.max_y - bounds.min_y);
  cells_.assign(kGridCols * kGridRows, {});
  const int n = static_cast<int>(keypoints_un.size());
  for (auto& c : cells_) c.reserve(std::max(1, n / (kGridCols * kGridRows) * 2));
  for (int i = 0; i < n; ++i) Add(i, keypoints_un[i].pt);
}

bool FeatureGrid::CellOf(const cv::Point2f& pt, int* cx, int* cy) const {
  *cx = static_cast<int>(std::round((pt.x - bounds_.min_x) * inv_cell_w_));
  *cy = static_cast<int>(std::round((pt.y - bounds_.min_y) * inv_cell_h_));
  return *cx >= 0 && *cx < kGridCols && *cy >= 0 && *cy < kGridRows;
}

FeatureGrid FeatureGrid::Subset(const std::vector<bool>& keep) const {
  FeatureGrid out;
  out.bounds_ = bounds_;
  out.inv_cell_w_ = inv_cell_w_;
  out.inv_cell_h_ = inv_cell_h_;
  out.cells_.resize(cells_.size());
  for (size_t c = 0; c < cells_.size(); ++c) {
    for (int idx : cells_[c]) {
      if (static_cast<size_t>(idx) < keep.size() && keep[idx]) out.cells_[c].push_back(idx);
    }
  }
  return out;
}

void FeatureGrid::Add(int index, const cv::Point2f& pt_un) {
  int cx, cy;
  if (CellOf(pt_un, &cx, &cy)) cells_[cy * kGridCols + cx].push_back(index);
}

std::vector<int> FeatureGrid::InArea(const std::vector<cv::KeyPoint>& keypoints_un, double x,
                                     double y, double r, int min_level, int max_level) const {
  std::vector<int> out;
  InAreaUnordered(keypoints_un, x, y, r, &out, min_level, max_level);
  std::sort(out.begin(), out.end());
  return out;
}

void FeatureGrid::InAreaUnordered(const std::vector<cv::KeyPoint>& keypoints_un, double x, double y,
                                  double r, std::vector<int>* out, int min_level,
                                  int max_level) const {
  out->clear();
  if (cells_.empty()) return;
  const int min_cx =
      std::max(0, static_cast<int>(std::floor((x - bounds_.min_x - r) * inv_cell_w_)));
  const int max_cx =
      std::min(kGridCols - 1, static_cast<int>(std::ceil((x - bounds_.min_x + r) * inv_cell_w_)));
  const int min_cy =
      std::max(0, static_cast<int>(std::floor((y - bounds_.min_y - r) * inv_cell_h_)));
  const int max_cy =
      std::min(kGridRows - 1, static_cast<int>(std::ceil((y - bounds_.min_y + r) * inv_cell_h_)));
  if (min_cx >= kGridCols || max_cx < 0 || min_cy >= kGridRows || max_cy < 0) return;
  const bool check_levels = min_level > 0 || max_level >= 0;
  for (int cy = min_cy; cy <= max_cy; ++cy) {
    for (int cx = min_cx; cx <= max_cx; ++cx) {
      for (int idx : cells_[cy * kGridCols + cx]) {
        const cv::KeyPoint& kp = keypoints_un[idx];
        if (check_levels) {
          if (kp.octave < min_level) continue;
          if (max_level >= 0 && kp.octave > max_level) continue;
        }
        if (std::abs(kp.pt.x - x) < r && std::abs(kp.pt.y - y) < r) out->push_back(idx);
      }
    }
  }
}

std::vector<int> FeatureGrid::NearLine(double a, double b, double c, double band) const {
  std::vector<int> out;
  NearLine(a, b, c, band, &out);
  return out;
}

void FeatureGrid::NearLine(double a, double b, double c, double band, std::vector<int>* out) const {
  out->clear();
  const double norm = std::hypot(a, b);
  if (cells_.empty() || !(norm > 0)) return;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<int> cells;
  WalkBand(a / norm, b / norm, c / norm, band, -kInf, kInf, &cells);
  for (int cell : cells) out->insert(out->end(), cells_[cell].begin(), cells_[cell].end());
}

void FeatureGrid::NearSegment(double x0, double y0, double x1, double y1, double band,
                              std::vector<int>* out) const {
  out->clear();
  std::vector<int> cells;
  CellsNearSegment(x0, y0, x1, y1, band, &cells);
  for (int cell : cells) out->insert(out->end(), cells_[cell].begin(), cells_[cell].end());
}

void FeatureGrid::CellsNearSegment(double x0, double y0, double x1, double y1, double band,
                                   std::vector<int>* cells) const {
  cells->clear();
  if (cells_.empty()) return;
  const double dx = x1 - x0, dy = y1 - y0;
  const double len = std::hypot(dx, dy);
  if (!(len > 1e-9)) {
    // A point: the band is a square around it (callers test the exact distance).
    const int cx0 = FirstCell(x0 - band, bounds_.min_x, inv_cell_w_, kGridCols);
    const int cx1 = LastCell(x0 + band, bounds_.min_x, inv_cell_w_, kGridCols);
    const int cy0 = FirstCell(y0 - band, bounds_.min_y, inv_cell_h_, kGridRows);
    const int cy1 = LastCell(y0 + band, bounds_.min_y, inv_cell_h_, kGridRows);
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) cells->push_back(cy * kGridCols + cx);
    }
    return;
  }
  // Normal (a, b) of the segment's line; c puts (x0, y0) on it.
  const double a = -dy / len, b = dx / len, c = -(a * x0 + b * y0);
  if (std::abs(b) >= std::abs(a)) {
    WalkBand(a, b, c, band, std::min(x0, x1) - band, std::max(x0, x1) + band, cells);
  } else {
    WalkBand(a, b, c, band, std::min(y0, y1) - band, std::max(y0, y1) + band, cells);
  }
}

void FeatureGrid::WalkBand(double a, double b, double c, double band, double lo, double hi,
                           std::vector<int>* cells) const {
  // Walks the cells along the axis the line runs closer to (the major one) and, for each, the
  // cells of the other axis that the band around the line covers there. p, q: the line's
  // coefficients of the major and the minor coordinate (p major + q minor + c = 0).
  auto walk = [&](double p, double q, double major_min, double inv_major, int n_major,
                  double minor_min, double inv_minor, int n_minor, auto cell) {
    const double major_w = 1.0 / inv_major;
    const double pad = band / std::abs(q);
    const int begin = FirstCell(lo, major_min, inv_major, n_major);
    const int end = LastCell(hi, major_min, inv_major, n_major);
    for (int i = begin; i <= end; ++i) {
      const double m0 = major_min + (i - 0.5) * major_w, m1 = m0 + major_w;
      const double na = -(p * m0 + c) / q, nb = -(p * m1 + c) / q;
      const double nlo = std::min(na, nb) - pad, nhi = std::max(na, nb) + pad;
      const int j0 = FirstCell(nlo, minor_min, inv_minor, n_minor);
      const int j1 = LastCell(nhi, minor_min, inv_minor, n_minor);
      for (int j = j0; j <= j1; ++j) cells->push_back(cell(i, j));
    }
  };
  // Cell (cx, cy) covers [min + (cx - 0.5) w, min + (cx + 0.5) w) because Add() rounds.
  if (std::abs(b) >= std::abs(a)) {
    walk(a, b, bounds_.min_x, inv_cell_w_, kGridCols, bounds_.min_y, inv_cell_h_, kGridRows,
         [](int cx, int cy) { return cy * kGridCols + cx; });
  } else {
    walk(b, a, bounds_.min_y, inv_cell_h_, kGridRows, bounds_.min_x, inv_cell_w_, kGridCols,
         [](int cy, int cx) { return cy * kGridCols + cx; });
  }
}

Frame::Frame(EntityId id_in, int64_t timestamp_ns_in, std::vector<cv::KeyPoint> keypoints_in,
             cv::Mat descriptors_in, const PinholeCamera& camera_in,
             std::shared_ptr<const ScalePyramid> pyramid_in, const ImageBounds& bounds_in)
    : id(id_in),
      timestamp_ns(timestamp_ns_in),
      camera(camera_in),
      pyramid(std::move(pyramid_in)),
      bounds(bounds_in),
      keypoints(std::move(keypoints_in)),
      descriptors(std::move(descriptors_in)) {
  keypoints_un = keypoints;
  if (camera.HasDistortion()) {
    for (auto& kp : keypoints_un) {
      const Eigen::Vector2d u = camera.Undistort({kp.pt.x, kp.pt.y});
      kp.pt = cv::Point2f(static_cast<float>(u.x()), static_cast<float>(u.y()));
    }
  }
  map_points.assign(keypoints.size(), nullptr);
  outlier.assign(keypoints.size(), false);
  flow_only.assign(keypoints.size(), false);
  grid.Build(keypoints_un, bounds);
}

int Frame::AddFlowOnlyKeypoint(const cv::Point2f& uv_measured, const cv::Mat& descriptor_row,
                               int octave, float angle) {
  cv::KeyPoint kp(uv_measured, 31.f * static_cast<float>(pyramid->scale[octave]), angle, 0.f,
                  octave);
  keypoints.push_back(kp);
  const Eigen::Vector2d u = camera.Undistort({uv_measured.x, uv_measured.y});
  kp.pt = cv::Point2f(static_cast<float>(u.x()), static_cast<float>(u.y()));
  keypoints_un.push_back(kp);
  if (descriptors.empty()) {
    descriptors = descriptor_row.clone();
  } else {
    // A copy of this frame shares the descriptor buffer, and push_back writes into its spare
    // rows in place, so two copies appending would overwrite each other's rows: a shared
    // buffer is copied first.
    if (descriptors.u != nullptr && descriptors.u->refcount > 1) descriptors = descriptors.clone();
    descriptors.push_back(descriptor_row);
  }
  map_points.push_back(nullptr);
  outlier.push_back(false);
  flow_only.push_back(true);
  const int index = N() - 1;
  grid.Add(index, kp.pt);
  return index;
}

int Frame::NumTrackedPoints() const {
  int n = 0;
  for (int i = 0; i < N(); ++i) n += (map_points[i] && !outlier[i]) ? 1 : 0;
  return n;
}

}  // namespace abslam
