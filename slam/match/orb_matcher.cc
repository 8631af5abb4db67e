#include "slam/match/orb_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/map/descriptor.h"
#include "slam/match/rotation_histogram.h"

// The matching loops are Hamming-distance bound: compile a popcnt clone, picked at load time
// when the CPU has it (the baseline x86-64 target has no popcnt instruction; no -march=native).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ABSLAM_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define ABSLAM_POPCNT_CLONES
#endif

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
  int n = static_cast<int>(ids.size());
  if (check_orientation_) {
    std::vector<int> kept = ids;
    FilterByRotation(diffs, &kept);
    for (size_t k = 0; k < ids.size(); ++k) {
      if (kept[k] < 0) {
        cur->map_points[ids[k]] = nullptr;
        --n;
      }
    }
  }
  return n;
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
  int n = static_cast<int>(ids.size());
  if (check_orientation_) {
    std::vector<int> kept = ids;
    FilterByRotation(diffs, &kept);
    for (size_t k = 0; k < ids.size(); ++k) {
      if (kept[k] < 0) {
        cur->map_points[ids[k]] = nullptr;
        --n;
      }
    }
  }
  return n;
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

ABSLAM_POPCNT_CLONES
int OrbMatcher::SearchForTriangulation(const KeyFrame* kf1, const KeyFrame* kf2,
                                       const Eigen::Matrix3d& F12,
                                       std::vector<std::pair<int, int>>* matches) const {
  matches->clear();
  // Epipole of kf1's centre in kf2.
  const Eigen::Vector3d c1_in_2 = kf2->cam_from_world() * kf1->CameraCenter();
  const bool epipole_valid = c1_in_2.z() > 1e-9;
  const double ex = epipole_valid ? kf2->camera.fx * c1_in_2.x() / c1_in_2.z() + kf2->camera.cx : 0;
  const double ey = epipole_valid ? kf2->camera.fy * c1_in_2.y() / c1_in_2.z() + kf2->camera.cy : 0;
  const ScalePyramid& pyr = *kf2->pyramid;

  // Widest epipolar band of any level: sqrt(3.84 sigma2(top level)).
  const double band = std::sqrt(3.84 * pyr.sigma2.back()) + 1.0;
  std::vector<bool> matched2(kf2->N(), false);
  std::vector<float> diffs;
  std::vector<int> ids;
  std::vector<std::pair<int, int>> raw;
  for (int i = 0; i < kf1->N(); ++i) {
    if (kf1->MapPointAt(i)) continue;
    const cv::Point2f& p1 = kf1->keypoints_un[i].pt;
    // Epipolar line in image 2: l = x1^T F12.
    const double a = p1.x * F12(0, 0) + p1.y * F12(1, 0) + F12(2, 0);
    const double b = p1.x * F12(0, 1) + p1.y * F12(1, 1) + F12(2, 1);
    const double c = p1.x * F12(0, 2) + p1.y * F12(1, 2) + F12(2, 2);
    const double den = a * a + b * b;
    if (den <= 0) continue;
    const double inv_den = 1.0 / den;
    const uint8_t* d1 = Row(kf1->descriptors, i);
    int best = kThLow + 1, second = 256, best_j = -1;
    for (int j : kf2->grid.NearLine(a, b, c, band)) {
      if (matched2[j] || kf2->MapPointAt(j)) continue;
      const cv::KeyPoint& kp2 = kf2->keypoints_un[j];
      const double num = a * kp2.pt.x + b * kp2.pt.y + c;
      if (num * num * inv_den >= 3.84 * pyr.sigma2[kp2.octave]) continue;
      const int d = HammingDistance256(d1, Row(kf2->descriptors, j));
      if (d > kThLow) continue;
      if (epipole_valid) {
        const double dx = ex - kp2.pt.x, dy = ey - kp2.pt.y;
        if (dx * dx + dy * dy < 100.0 * pyr.scale[kp2.octave]) continue;
      }
      if (d < best) {
        second = best;
        best = d;
        best_j = j;
      } else if (d < second) {
        second = d;
      }
    }
    // Ratio test: without a BoW node the candidate band spans the image, so ambiguity is real.
    if (best_j < 0 || best > nn_ratio_ * second) continue;
    matched2[best_j] = true;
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
