// Relocalisation without a vocabulary (issue 7): the frame's descriptors against the map points
// of the keyframes nearest the last known pose, brute-force Hamming with the 0.75 ratio test,
// PnP RANSAC, then the projection-search refinement of ORB-SLAM3 (reference section 3g).
#include <spdlog/spdlog.h>

#include <algorithm>

#include "slam/match/orb_matcher.h"
#include "slam/solve/pnp.h"
#include "slam/tracking/frame_pose.h"
#include "slam/tracking/tracker.h"

namespace abslam {

namespace {

constexpr int kRelocCandidates = 8;  // keyframes tried per frame, nearest first

std::set<MapPoint*, ById> FoundSet(const Frame& frame) {
  std::set<MapPoint*, ById> found;
  for (MapPoint* p : frame.map_points) {
    if (p) found.insert(p);
  }
  return found;
}

}  // namespace

bool Tracker::Relocalize(Frame* frame, TrackOutput* out) {
  std::vector<KeyFrame*> candidates = map_->KeyFrames();
  if (candidates.empty()) return false;
  if (last_known_center_) {
    const Eigen::Vector3d c = *last_known_center_;
    std::stable_sort(candidates.begin(), candidates.end(), [&](KeyFrame* a, KeyFrame* b) {
      return (a->CameraCenter() - c).squaredNorm() < (b->CameraCenter() - c).squaredNorm();
    });
  } else {
    std::reverse(candidates.begin(), candidates.end());  // most recent first
  }
  if (candidates.size() > kRelocCandidates) candidates.resize(kRelocCandidates);

  const OrbMatcher matcher(0.75, true);
  const OrbMatcher refine(0.9, true);
  for (KeyFrame* kf : candidates) {
    if (kf->bad()) continue;
    std::vector<MapPoint*> matches;
    const int n = matcher.SearchByDescriptors(kf, *frame, &matches);
    out->n_orb_matches = std::max(out->n_orb_matches, n);
    if (n < 15) continue;
    std::vector<Eigen::Vector3d> p_in_world;
    std::vector<Eigen::Vector2d> uv;
    std::vector<int> index;
    for (int i = 0; i < frame->N(); ++i) {
      if (!matches[i]) continue;
      p_in_world.push_back(matches[i]->position());
      uv.emplace_back(frame->keypoints_un[i].pt.x, frame->keypoints_un[i].pt.y);
      index.push_back(i);
    }
    PnpRansacOptions pnp;
    pnp.seed = options_.seed;
    const std::optional<PnpResult> sol = SolvePnpRansac(camera_.K(), p_in_world, uv, pnp);
    if (!sol) continue;
    std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
    std::fill(frame->outlier.begin(), frame->outlier.end(), false);
    for (int k : sol->inliers) frame->map_points[index[k]] = matches[index[k]];
    frame->cam_from_world = sol->cam_from_world;
    int good = OptimizeFramePose(frame);
    if (good < 10) continue;
    good = DropOutliers(frame);
    if (good < 50) {
      int added = refine.SearchByProjection(frame, kf, FoundSet(*frame), 10, 100);
      if (added + good >= 50) {
        OptimizeFramePose(frame);
        good = DropOutliers(frame);
        if (good > 30 && good < 50) {
          added = refine.SearchByProjection(frame, kf, FoundSet(*frame), 3, 64);
          if (good + added >= 50) {
            OptimizeFramePose(frame);
            good = DropOutliers(frame);
          }
        }
      }
    }
    if (good >= 50) {
      last_reloc_frame_id_ = frame->id;
      reference_kf_ = kf;
      frame->reference_kf = kf;
      spdlog::info("relocalised frame {} against keyframe {} ({} inliers)", frame->id, kf->id(),
                   good);
      return true;
    }
  }
  frame->cam_from_world.reset();
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  return false;
}

}  // namespace abslam
