// One tracked image: its ORB keypoints (measured and undistorted), descriptors, the 64x48
// feature grid used by every projection search, and the map point matched to each keypoint.
// Pixels: keypoints are measured (distorted) level-0 pixels, keypoints_un are undistorted.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam {

class MapPoint;
class KeyFrame;
using EntityId = uint64_t;

// Scale of every pyramid level (docs/tracking.md): scale = factor^level,
// sigma2 = scale^2 (the information weight of an observation is 1 / sigma2).
struct ScalePyramid {
  int n_levels = 8;
  double scale_factor = 1.2;
  double log_scale_factor = 0.0;
  std::vector<double> scale, inv_scale, sigma2, inv_sigma2;
  static std::shared_ptr<const ScalePyramid> Make(int n_levels, double scale_factor);
  // Level at which a point at `distance` is expected, given the max distance of its point.
  int PredictLevel(double distance, double max_distance) const;
};

// Undistorted image bounds (the corners of the measured image, undistorted).
struct ImageBounds {
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;
  static ImageBounds Of(const PinholeCamera& camera);
  bool Contains(double x, double y) const {
    return x >= min_x && x < max_x && y >= min_y && y < max_y;
  }
};

constexpr int kGridCols = 64;
constexpr int kGridRows = 48;

// Keypoint indices bucketed by undistorted position into kGridCols x kGridRows cells.
class FeatureGrid {
 public:
  void Build(const std::vector<cv::KeyPoint>& keypoints_un, const ImageBounds& bounds);
  void Add(int index, const cv::Point2f& pt_un);
  // Indices of keypoints inside the square window of half-side r around (x, y) whose octave is
  // in [min_level, max_level] (negative = no limit on that side).
  std::vector<int> InArea(const std::vector<cv::KeyPoint>& keypoints_un, double x, double y,
                          double r, int min_level = -1, int max_level = -1) const;
  // The same indices in cell order, into a caller-owned buffer (cleared first) and not sorted,
  // for hot loops whose result does not depend on the order.
  void InAreaUnordered(const std::vector<cv::KeyPoint>& keypoints_un, double x, double y, double r,
                       std::vector<int>* out, int min_level = -1, int max_level = -1) const;
  // Indices of keypoints in the cells crossed by the band |a x + b y + c| / |(a, b)| <= band
  // (a superset: callers test the exact distance), in a deterministic cell order.
  std::vector<int> NearLine(double a, double b, double c, double band) const;
  // The same into a caller-owned buffer (cleared first), so hot loops do not allocate.
  void NearLine(double a, double b, double c, double band, std::vector<int>* out) const;
  // Indices of keypoints in the cells within `band` of the segment (x0, y0)-(x1, y1): the cells
  // of NearLine limited to the segment's extent plus band (a superset, deterministic order).
  void NearSegment(double x0, double y0, double x1, double y1, double band,
                   std::vector<int>* out) const;
  // The cells NearSegment reads (indices cy * kGridCols + cx, in its order), for callers that
  // keep their own per-cell subsets (see Cell()).
  void CellsNearSegment(double x0, double y0, double x1, double y1, double band,
                        std::vector<int>* cells) const;
  // The same grid holding only the indices i with keep[i] (keep has one entry per index), for
  // repeated window queries over a subset.
  FeatureGrid Subset(const std::vector<bool>& keep) const;
  static constexpr int NumCells() { return kGridCols * kGridRows; }
  const std::vector<int>& Cell(int index) const { return cells_[index]; }
  bool empty() const { return cells_.empty(); }

 private:
  bool CellOf(const cv::Point2f& pt, int* cx, int* cy) const;
  // Cells of the band around the normalised line a x + b y + c = 0, columns (or rows, for a
  // steep line) limited to [lo, hi] in x (or y).
  void WalkBand(double a, double b, double c, double band, double lo, double hi,
                std::vector<int>* cells) const;
  ImageBounds bounds_;
  double inv_cell_w_ = 0, inv_cell_h_ = 0;
  std::vector<std::vector<int>> cells_;
};

class Frame {
 public:
  Frame() = default;
  Frame(EntityId id, int64_t timestamp_ns, std::vector<cv::KeyPoint> keypoints, cv::Mat descriptors,
        const PinholeCamera& camera, std::shared_ptr<const ScalePyramid> pyramid,
        const ImageBounds& bounds);

  int N() const { return static_cast<int>(keypoints.size()); }
  std::vector<int> GetFeaturesInArea(double x, double y, double r, int min_level = -1,
                                     int max_level = -1) const {
    return grid.InArea(keypoints_un, x, y, r, min_level, max_level);
  }
  // Appends an observation that has no ORB keypoint of its own (an optical-flow track that did
  // not snap): measured position, its undistorted position and the descriptor/octave/angle it
  // carries over. Returns its index.
  int AddFlowOnlyKeypoint(const cv::Point2f& uv_measured, const cv::Mat& descriptor_row, int octave,
                          float angle);
  Eigen::Vector3d CameraCenter() const { return cam_from_world->Inverse().translation; }
  int NumTrackedPoints() const;  // non-null, non-outlier map points

  EntityId id = 0;
  int64_t timestamp_ns = 0;
  PinholeCamera camera;
  std::shared_ptr<const ScalePyramid> pyramid;
  ImageBounds bounds;
  std::vector<cv::KeyPoint> keypoints;     // measured (distorted)
  std::vector<cv::KeyPoint> keypoints_un;  // undistorted, same order
  cv::Mat descriptors;                     // N x 32 CV_8U
  std::vector<MapPoint*> map_points;       // per keypoint, nullptr = unmatched
  std::vector<bool> outlier;               // per keypoint, set by pose optimisation
  std::vector<bool> flow_only;             // per keypoint, true for AddFlowOnlyKeypoint entries
  FeatureGrid grid;
  std::optional<Rigid3d> cam_from_world;
  KeyFrame* reference_kf = nullptr;
};

}  // namespace abslam
