// ORB-SLAM3's matcher searches (orb_matcher.h). One file over 500 lines: the searches share the
// candidate loops and the orientation helpers below, which are internal to this translation
// unit so that the compiler can inline them into each popcnt clone (ABSLAM_POPCNT_CLONES).
#include "slam/match/orb_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/map/descriptor.h"
#include "slam/match/rotation_histogram.h"

namespace abslam {

namespace {

inline const uint8_t* Row(const cv::Mat& m, int i) { return m.ptr<uint8_t>(i); }

// Projects p_in_world with cam_from_world; false when behind the camera.
inline bool ProjectPoint(const PinholeCamera& cam, const Rigid3d& cam_from_world,
                         const Eigen::Vector3d& p_in_world, double* u, double* v, double* z) {
  const Eigen::Vector3d pc = cam_from_world * p_in_world;
  *z = pc.z();
  if (pc.z() <= 0) return false;
  *u = cam.fx * pc.x() / pc.z() + cam.cx;
  *v = cam.fy * pc.y() / pc.z() + cam.cy;
  return true;
}

}  // namespace

void FilterByRotation(const std::vector<float>& angle_diff, std::vector<int>* ids) {
  const std::vector<bool> keep = RotationConsistency(angle_diff, kHistoLength, false);
  for (size_t k = 0; k < keep.size(); ++k) {
    if (!keep[k]) (*ids)[k] = -1;
  }
}

bool IsInFrustum(const Frame& frame, MapPoint* point, double view_cos_limit) {
  point->track_in_view = false;
  const Eigen::Vector3d& p = point->position();
  double u, v, z;
  if (!ProjectPoint(frame.camera, *frame.cam_from_world, p, &u, &v, &z)) return false;
  if (!frame.bounds.Contains(u, v)) return false;
  const Eigen::Vector3d po = p - frame.CameraCenter();
  const double dist = po.norm();
  if (dist < point->MinDistanceInvariance() || dist > point->MaxDistanceInvariance()) return false;
  const double view_cos = po.dot(point->normal()) / dist;
  if (view_cos < view_cos_limit) return false;
  point->track_in_view = true;
  point->track_proj_x = u;
  point->track_proj_y = v;
  point->track_scale_level = point->PredictLevel(dist, *frame.pyramid);
  point->track_view_cos = view_cos;
  return true;
}

ABSLAM_POPCNT_CLONES
int OrbMatcher::SearchForInitialization(const Frame& f1, const Frame& f2,
                                        std::vector<cv::Point2f>* prev_matched,
                                        std::vector<int>* matches12, int window) const {
  matches12->assign(f1.N(), -1);
  std::vector<int> dist21(f2.N(), std::numeric_limits<int>::max());
  std::vector<int> matches21(f2.N(), -1);
  for (int i1 = 0; i1 < f1.N(); ++i1) {
    const cv::KeyPoint& kp1 = f1.keypoints_un[i1];
    if (kp1.octave > 0) continue;
    const cv::Point2f& c = (*prev_matched)[i1];
    const std::vector<int> candidates = f2.GetFeaturesInArea(c.x, c.y, window, 0, 0);
    int best = std::numeric_limits<int>::max(), second = best, best_i2 = -1;
    const uint8_t* d1 = Row(f1.descriptors, i1);
    for (int i2 : candidates) {
      const int d = HammingDistance256(d1, Row(f2.descriptors, i2));
      if (dist21[i2] <= d) continue;
      if (d < best) {
        second = best;
        best = d;
        best_i2 = i2;
      } else if (d < second) {
        second = d;
      }
    }
    if (best_i2 < 0 || best > kThLow || best >= nn_ratio_ * second) continue;
    if (matches21[best_i2] >= 0) (*matches12)[matches21[best_i2]] = -1;  // a better match steals it
    (*matches12)[i1] = best_i2;
    matches21[best_i2] = i1;
    dist21[best_i2] = best;
  }
  if (check_orientation_) {
    std::vector<float> diffs;
    std::vector<int> ids;
    for (int i1 = 0; i1 < f1.N(); ++i1) {
      if ((*matches12)[i1] < 0) continue;
      diffs.push_back(f1.keypoints_un[i1].angle - f2.keypoints_un[(*matches12)[i1]].angle);
      ids.push_back(i1);
    }
    std::vector<int> kept = ids;
    FilterByRotation(diffs, &kept);
    for (size_t k = 0; k < ids.size(); ++k) {
      if (kept[k] < 0) (*matches12)[ids[k]] = -1;
    }
  }
  int n = 0;
  for (int i1 = 0; i1 < f1.N(); ++i1) {
    const int i2 = (*matches12)[i1];
    if (i2 < 0) continue;
    (*prev_matched)[i1] = f2.keypoints_un[i2].pt;
    ++n;
  }
  return n;
}

namespace {

// The projection searches' orientation check: the matches `ids` of `cur` (angle differences
// `diffs`) outside the histogram's main bins are unmatched; returns the matches left.
int UnmatchRotationOutliers(const std::vector<float>& diffs, const std::vector<int>& ids,
                            Frame* cur) {
  int n = static_cast<int>(ids.size());
  std::vector<int> kept = ids;
  FilterByRotation(diffs, &kept);
  for (size_t k = 0; k < ids.size(); ++k) {
    if (kept[k] < 0) {
      cur->map_points[ids[k]] = nullptr;
      --n;
    }
  }
  return n;
}

}  // namespace

ABSLAM_POPCNT_CLONES
int OrbMatcher::SearchByProjection(Frame* cur, const Frame& last, double th) const {
  std::vector<float> diffs;
  std::vector<int> ids;
  const Rigid3d& pose = *cur->cam_from_world;
  const ScalePyramid& pyr = *cur->pyramid;
  for (int i = 0; i < last.N(); ++i) {
    MapPoint* point = last.map_points[i];
    if (point == nullptr || last.outlier[i] || point->bad()) continue;
    double u, v, z;
    if (!ProjectPoint(cur->camera, pose, point->position(), &u, &v, &z)) continue;
    if (!cur->bounds.Contains(u, v)) continue;
    const int last_octave = last.keypoints_un[i].octave;
    const double radius = th * pyr.scale[last_octave];
    const std::vector<int> candidates =
        cur->GetFeaturesInArea(u, v, radius, std::max(0, last_octave - 1), last_octave + 1);
    if (candidates.empty()) continue;
    const uint8_t* d_point = point->descriptor().ptr<uint8_t>();
    int best = 256, best_idx = -1;
    for (int i2 : candidates) {
      MapPoint* existing = cur->map_points[i2];
      if (existing && existing->NumObservations() > 0) continue;
      const int d = HammingDistance256(d_point, Row(cur->descriptors, i2));
      if (d < best) {
        best = d;
        best_idx = i2;
      }
    }
    if (best_idx < 0 || best > kThHigh) continue;
    cur->map_points[best_idx] = point;
    cur->outlier[best_idx] = false;
    diffs.push_back(last.keypoints_un[i].angle - cur->keypoints_un[best_idx].angle);
    ids.push_back(best_idx);
  }
  return check_orientation_ ? UnmatchRotationOutliers(diffs, ids, cur)
                            : static_cast<int>(ids.size());
}

ABSLAM_POPCNT_CLONES
int OrbMatcher::SearchByProjection(Frame* cur, const std::vector<MapPoint*>& points,
                                   double th) const {
  int n = 0;
  const ScalePyramid& pyr = *cur->pyramid;
  for (MapPoint* point : points) {
    if (!point->track_in_view || point->bad()) continue;
    const int level = point->track_scale_level;
    double r = RadiusByViewingCos(point->track_view_cos);
    if (th != 1.0) r *= th;
    const std::vector<int> candidates =
        cur->GetFeaturesInArea(point->track_proj_x, point->track_proj_y, r * pyr.scale[level],
                               std::max(0, level - 1), level);
    if (candidates.empty()) continue;
    const uint8_t* d_point = point->descriptor().ptr<uint8_t>();
    int best = 256, second = 256, best_level = -1, second_level = -1, best_idx = -1;
    for (int idx : candidates) {
      MapPoint* existing = cur->map_points[idx];
      if (existing && existing->NumObservations() > 0) continue;
      const int d = HammingDistance256(d_point, Row(cur->descriptors, idx));
      const int kp_level = cur->keypoints_un[idx].octave;
      if (d < best) {
        second = best;
        second_level = best_level;
        best = d;
        best_level = kp_level;
        best_idx = idx;
      } else if (d < second) {
        second = d;
        second_level = kp_level;
      }
    }
    if (best_idx < 0 || best > kThHigh) continue;
    if (best_level == second_level && best > nn_ratio_ * second) continue;
    cur->map_points[best_idx] = point;
    cur->outlier[best_idx] = false;
    ++n;
  }
  return n;
}

ABSLAM_POPCNT_CLONES
int OrbMatcher::SearchByProjection(Frame* cur, const KeyFrame* kf,
                                   const std::set<MapPoint*, ById>& already_found, double th,
                                   int orb_dist) const {
  std::vector<float> diffs;
  std::vector<int> ids;
  const Rigid3d& pose = *cur->cam_from_world;
  const Eigen::Vector3d center = cur->CameraCenter();
  const ScalePyramid& pyr = *cur->pyramid;
  for (int i = 0; i < kf->N(); ++i) {
    MapPoint* point = kf->MapPointAt(i);
    if (point == nullptr || point->bad() || already_found.count(point)) continue;
    double u, v, z;
    if (!ProjectPoint(cur->camera, pose, point->position(), &u, &v, &z)) continue;
    if (!cur->bounds.Contains(u, v)) continue;
    const double dist = (point->position() - center).norm();
    if (dist < point->MinDistanceInvariance() || dist > point->MaxDistanceInvariance()) continue;
    const int level = point->PredictLevel(dist, pyr);
    const std::vector<int> candidates =
        cur->GetFeaturesInArea(u, v, th * pyr.scale[level], std::max(0, level - 1), level + 1);
    const uint8_t* d_point = point->descriptor().ptr<uint8_t>();
    int best = 256, best_idx = -1;
    for (int idx : candidates) {
      if (cur->map_points[idx]) continue;
      const int d = HammingDistance256(d_point, Row(cur->descriptors, idx));
      if (d < best) {
        best = d;
        best_idx = idx;
      }
    }
    if (best_idx < 0 || best > orb_dist) continue;
    cur->map_points[best_idx] = point;
    cur->outlier[best_idx] = false;
    diffs.push_back(kf->keypoints_un[i].angle - cur->keypoints_un[best_idx].angle);
    ids.push_back(best_idx);
  }
  return check_orientation_ ? UnmatchRotationOutliers(diffs, ids, cur)
                            : static_cast<int>(ids.size());
}

ABSLAM_POPCNT_CLONES
int OrbMatcher::SearchByDescriptors(const KeyFrame* kf, const Frame& f,
                                    std::vector<MapPoint*>* matches) const {
  matches->assign(f.N(), nullptr);
  std::vector<int> best_dist(f.N(), 256);
  std::vector<int> source(f.N(), -1);
  for (int i = 0; i < kf->N(); ++i) {
    MapPoint* point = kf->MapPointAt(i);
    if (point == nullptr || point->bad()) continue;
    const uint8_t* d_kf = Row(kf->descriptors, i);
    int best = 256, second = 256, best_idx = -1;
    for (int j = 0; j < f.N(); ++j) {
      const int d = HammingDistance256(d_kf, Row(f.descriptors, j));
      if (d < best) {
        second = best;
        best = d;
        best_idx = j;
      } else if (d < second) {
        second = d;
      }
    }
    if (best_idx < 0 || best > kThLow || best >= nn_ratio_ * second) continue;
    if (best >= best_dist[best_idx]) continue;
    best_dist[best_idx] = best;
    (*matches)[best_idx] = point;
    source[best_idx] = i;
  }
  std::vector<float> diffs;
  std::vector<int> ids;
  for (int j = 0; j < f.N(); ++j) {
    if (!(*matches)[j]) continue;
    diffs.push_back(kf->keypoints_un[source[j]].angle - f.keypoints_un[j].angle);
    ids.push_back(j);
  }
  int n = static_cast<int>(ids.size());
  if (check_orientation_) {
    std::vector<int> kept = ids;
    FilterByRotation(diffs, &kept);
    for (size_t k = 0; k < ids.size(); ++k) {
      if (kept[k] < 0) {
        (*matches)[ids[k]] = nullptr;
        --n;
      }
    }
  }
  return n;
}

int OrbMatcher::SearchForTriangulation(const KeyFrame* kf1, const KeyFrame* kf2,
                                       const Eigen::Matrix3d& F12,
                                       std::vector<std::pair<int, int>>* matches) const {
  return SearchForTriangulation(kf1, kf2, F12, TriangulationLimits{}, matches);
}

namespace {

// The part of kf1's viewing ray through pixel (x, y) allowed by the limits that lies in front of
// kf2, projected into kf2: endpoints (u0, v0) and (u1, v1). False when nothing is left.
class EpipolarSegment {
 public:
  EpipolarSegment(const KeyFrame* kf1, const KeyFrame* kf2, const TriangulationLimits& limits)
      : cam2_(kf2->camera), limits_(limits) {
    const Rigid3d c2_from_c1 = kf2->cam_from_world() * kf1->world_from_cam();
    k1_inv_ = kf1->camera.K().inverse();
    r21_ = c2_from_c1.RotationMatrix();
    t21_ = c2_from_c1.translation;
    c2_in_c1_ = c2_from_c1.Inverse().translation;
    baseline_ = c2_in_c1_.norm();
    const double c = std::clamp(limits.max_cos_parallax, 0.0, 1.0);
    cot_min_parallax_ = c < 1.0 ? c / std::sqrt(1.0 - c * c) : -1.0;  // < 0: no limit
    min_z2_ = 1e-6 * std::max(1.0, baseline_);
  }

  // The segment of kf1's keypoint `index` at pixel (x, y).
  bool Project(int index, double x, double y, double* u0, double* v0, double* u1,
               double* v1) const {
    const Eigen::Vector3d ray1 = k1_inv_ * Eigen::Vector3d(x, y, 1.0);  // z = 1: depth units
    double lo = std::max(0.0, limits_.min_depth), hi = limits_.max_depth;
    if (limits_.keypoint_depth && (*limits_.keypoint_depth)[index]) {
      lo = std::max(lo, (*limits_.keypoint_depth)[index]->min_depth);
      hi = std::min(hi, (*limits_.keypoint_depth)[index]->max_depth);
    }
    if (cot_min_parallax_ >= 0 && baseline_ > 0) {
      const double ray_norm = ray1.norm();
      const double cos_a1 = std::clamp(ray1.dot(c2_in_c1_) / (ray_norm * baseline_), -1.0, 1.0);
      const double sin_a1 = std::sqrt(1.0 - cos_a1 * cos_a1);
      const double max_dist = baseline_ * (sin_a1 * cot_min_parallax_ + cos_a1);
      const double min_dist = baseline_ * cos_a1;
      hi = std::min(hi, max_dist * limits_.distance_margin / ray_norm);
      lo = std::max(lo, min_dist / limits_.distance_margin / ray_norm);
    }
    // Depth in kf2: z2(d) = d a.z + t.z must stay above a small positive margin.
    const Eigen::Vector3d a = r21_ * ray1;
    if (a.z() > 0) {
      lo = std::max(lo, (min_z2_ - t21_.z()) / a.z());
    } else if (a.z() < 0) {
      hi = std::min(hi, (min_z2_ - t21_.z()) / a.z());
    } else if (t21_.z() <= min_z2_) {
      return false;
    }
    if (!(lo <= hi)) return false;
    ProjectAt(a, lo, u0, v0);
    ProjectAt(a, hi, u1, v1);
    return std::isfinite(*u0) && std::isfinite(*v0) && std::isfinite(*u1) && std::isfinite(*v1);
  }

 private:
  // Projection of the ray point at depth d (a = R21 ray1); infinite d gives the vanishing point
  // when the ray goes away from kf2 (a.z > 0), else a far point on it.
  void ProjectAt(const Eigen::Vector3d& a, double d, double* u, double* v) const {
    Eigen::Vector3d p = d * a + t21_;
    if (std::isinf(d)) p = a.z() > 0 ? a : Eigen::Vector3d(1e12 * a + t21_);
    *u = cam2_.fx * p.x() / p.z() + cam2_.cx;
    *v = cam2_.fy * p.y() / p.z() + cam2_.cy;
  }

  const PinholeCamera& cam2_;
  TriangulationLimits limits_;
  Eigen::Matrix3d k1_inv_, r21_;
  Eigen::Vector3d t21_, c2_in_c1_;
  double baseline_ = 0, cot_min_parallax_ = -1, min_z2_ = 0;
};

}  // namespace

ABSLAM_POPCNT_CLONES
int OrbMatcher::SearchForTriangulation(const KeyFrame* kf1, const KeyFrame* kf2,
                                       const Eigen::Matrix3d& F12,
                                       const TriangulationLimits& limits,
                                       std::vector<std::pair<int, int>>* matches) const {
  matches->clear();
  // Epipole of kf1's centre in kf2.
  const Eigen::Vector3d c1_in_2 = kf2->cam_from_world() * kf1->CameraCenter();
  const bool epipole_valid = c1_in_2.z() > 1e-9;
  const double ex = epipole_valid ? kf2->camera.fx * c1_in_2.x() / c1_in_2.z() + kf2->camera.cx : 0;
  const double ey = epipole_valid ? kf2->camera.fy * c1_in_2.y() / c1_in_2.z() + kf2->camera.cy : 0;
  const ScalePyramid& pyr = *kf2->pyramid;
  const EpipolarSegment segment(kf1, kf2, limits);

  // Widest epipolar band of any level: sqrt(3.84 sigma2(top level)).
  const double band = std::sqrt(3.84 * pyr.sigma2.back()) + 1.0;
  // Keypoints of kf2 still open (no map point, not matched yet in this call) and away from the
  // epipole, gathered per grid cell (compressed rows) with what the tests below read, so the
  // walks touch only them.
  struct Candidate {
    double x, y, tol2;  // undistorted position; epipolar tolerance 3.84 sigma2(octave)
    int index;
  };
  std::vector<uint8_t> open2(kf2->N());
  for (int j = 0; j < kf2->N(); ++j) open2[j] = kf2->MapPointAt(j) ? 0 : 1;
  std::vector<int> cell_begin(FeatureGrid::NumCells() + 1, 0);
  std::vector<Candidate> cell_items;
  cell_items.reserve(kf2->N());
  if (!kf2->grid.empty()) {
    for (int cell = 0; cell < FeatureGrid::NumCells(); ++cell) {
      for (int j : kf2->grid.Cell(cell)) {
        if (!open2[j]) continue;
        const cv::KeyPoint& kp2 = kf2->keypoints_un[j];
        if (epipole_valid) {
          const double dx = ex - kp2.pt.x, dy = ey - kp2.pt.y;
          if (dx * dx + dy * dy < 100.0 * pyr.scale[kp2.octave]) continue;
        }
        cell_items.push_back({kp2.pt.x, kp2.pt.y, 3.84 * pyr.sigma2[kp2.octave], j});
      }
      cell_begin[cell + 1] = static_cast<int>(cell_items.size());
    }
  }
  std::vector<float> diffs;
  std::vector<int> ids;
  std::vector<std::pair<int, int>> raw;
  std::vector<int> cells;
  cells.reserve(512);
  for (int i = 0; i < kf1->N(); ++i) {
    if (kf1->MapPointAt(i)) continue;
    const cv::Point2f& p1 = kf1->keypoints_un[i].pt;
    double u0, v0, u1, v1;
    if (!segment.Project(i, p1.x, p1.y, &u0, &v0, &u1, &v1)) continue;
    // Epipolar line in image 2: l = x1^T F12, normalised so that l . (x, y, 1) is a distance.
    const double la = p1.x * F12(0, 0) + p1.y * F12(1, 0) + F12(2, 0);
    const double lb = p1.x * F12(0, 1) + p1.y * F12(1, 1) + F12(2, 1);
    const double lc = p1.x * F12(0, 2) + p1.y * F12(1, 2) + F12(2, 2);
    const double norm = std::hypot(la, lb);
    if (!(norm > 0)) continue;
    const double a = la / norm, b = lb / norm, c = lc / norm;
    // Position along the segment: s = (p - e0) . dir in [0, len] (plus the level's tolerance).
    const double seg_len = std::hypot(u1 - u0, v1 - v0);
    const double dir_x = seg_len > 1e-9 ? (u1 - u0) / seg_len : 0.0;
    const double dir_y = seg_len > 1e-9 ? (v1 - v0) / seg_len : 0.0;
    kf2->grid.CellsNearSegment(u0, v0, u1, v1, band, &cells);
    const uint8_t* d1 = Row(kf1->descriptors, i);
    int best = kThLow + 1, second = 256, best_j = -1;
    for (int cell : cells) {
      for (int k = cell_begin[cell]; k < cell_begin[cell + 1]; ++k) {
        const Candidate& cand = cell_items[k];
        const double dist = a * cand.x + b * cand.y + c;
        if (dist * dist >= cand.tol2) continue;
        const double s = (cand.x - u0) * dir_x + (cand.y - v0) * dir_y;
        if ((s < 0 && s * s >= cand.tol2) ||
            (s > seg_len && (s - seg_len) * (s - seg_len) >= cand.tol2)) {
          continue;
        }
        const int j = cand.index;
        if (!open2[j]) continue;
        const int d = HammingDistance256(d1, Row(kf2->descriptors, j));
        if (d > kThLow) continue;
        if (d < best) {
          second = best;
          best = d;
          best_j = j;
        } else if (d < second) {
          second = d;
        }
      }
    }
    // Ratio test: without a BoW node the segment can still hold look-alikes (repeated texture).
    if (best_j < 0 || best > nn_ratio_ * second) continue;
    open2[best_j] = 0;
    raw.emplace_back(i, best_j);
    diffs.push_back(kf1->keypoints_un[i].angle - kf2->keypoints_un[best_j].angle);
    ids.push_back(static_cast<int>(raw.size()) - 1);
  }
  // The triangulation matcher runs the histogram even though checkOri is false (section 3a).
  std::vector<int> kept = ids;
  FilterByRotation(diffs, &kept);
  for (size_t k = 0; k < raw.size(); ++k) {
    if (kept[k] >= 0) matches->push_back(raw[k]);
  }
  return static_cast<int>(matches->size());
}

ABSLAM_POPCNT_CLONES
int OrbMatcher::Fuse(KeyFrame* kf, const std::vector<MapPoint*>& points, double th) const {
  const Rigid3d& pose = kf->cam_from_world();
  const Eigen::Vector3d center = kf->CameraCenter();
  const ScalePyramid& pyr = *kf->pyramid;
  int n_fused = 0;
  for (MapPoint* point : points) {
    if (point == nullptr || point->bad() || point->IsInKeyFrame(kf)) continue;
    double u, v, z;
    if (!ProjectPoint(kf->camera, pose, point->position(), &u, &v, &z)) continue;
    if (!kf->IsInImage(u, v)) continue;
    const Eigen::Vector3d po = point->position() - center;
    const double dist = po.norm();
    if (dist < point->MinDistanceInvariance() || dist > point->MaxDistanceInvariance()) continue;
    if (po.dot(point->normal()) < 0.5 * dist) continue;
    const int level = point->PredictLevel(dist, pyr);
    const std::vector<int> candidates = kf->GetFeaturesInArea(u, v, th * pyr.scale[level]);
    const uint8_t* d_point = point->descriptor().ptr<uint8_t>();
    int best = 256, best_idx = -1;
    for (int idx : candidates) {
      const cv::KeyPoint& kp = kf->keypoints_un[idx];
      if (kp.octave < level - 1 || kp.octave > level) continue;
      const double ex = u - kp.pt.x, ey = v - kp.pt.y;
      if ((ex * ex + ey * ey) * pyr.inv_sigma2[kp.octave] > 5.99) continue;
      const int d = HammingDistance256(d_point, Row(kf->descriptors, idx));
      if (d < best) {
        best = d;
        best_idx = idx;
      }
    }
    if (best_idx < 0 || best > kThLow) continue;
    MapPoint* existing = kf->MapPointAt(best_idx);
    if (existing && !existing->bad()) {
      if (existing->NumObservations() > point->NumObservations()) {
        point->Replace(existing);
      } else {
        existing->Replace(point);
      }
    } else {
      point->AddObservation(kf, best_idx);
      kf->SetMapPoint(best_idx, point);
    }
    ++n_fused;
  }
  return n_fused;
}

}  // namespace abslam
