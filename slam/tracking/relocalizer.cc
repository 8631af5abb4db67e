#include "slam/tracking/relocalizer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <set>
#include <unordered_set>

#include "slam/map/map.h"
#include "slam/match/orb_matcher.h"
#include "slam/solve/pnp.h"
#include "slam/tracking/frame_pose.h"

namespace abslam {

namespace {

constexpr int kMinMatches = 15;     // descriptor matches to try PnP
constexpr int kMinPnpInliers = 10;  // after the first pose optimisation
constexpr int kMinInliers = 50;     // relocalised

std::set<MapPoint*, ById> FoundSet(const Frame& frame) {
  std::set<MapPoint*, ById> found;
  for (MapPoint* p : frame.map_points) {
    if (p) found.insert(p);
  }
  return found;
}

}  // namespace

std::vector<KeyFrame*> Relocalizer::NearestKeyFrames(
    const Map& map, const std::optional<Eigen::Vector3d>& last_center) const {
  std::vector<KeyFrame*> candidates = map.KeyFrames();
  if (last_center) {
    const Eigen::Vector3d c = *last_center;
    std::stable_sort(candidates.begin(), candidates.end(), [&](KeyFrame* a, KeyFrame* b) {
      return (a->CameraCenter() - c).squaredNorm() < (b->CameraCenter() - c).squaredNorm();
    });
  } else {
    std::reverse(candidates.begin(), candidates.end());  // most recent first
  }
  if (candidates.size() > kNearestCandidates) candidates.resize(kNearestCandidates);
  return candidates;
}

bool Relocalizer::TryKeyFrame(Frame* frame, KeyFrame* kf, TrackOutput* out) const {
  std::vector<MapPoint*> matches;
  const int n = OrbMatcher(0.75, true).SearchByDescriptors(kf, *frame, &matches);
  out->n_orb_matches = std::max(out->n_orb_matches, n);
  if (n < kMinMatches) return false;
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
  pnp.seed = seed_;
  const std::optional<PnpResult> sol = SolvePnpRansac(camera_.K(), p_in_world, uv, pnp);
  if (!sol) return false;
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  std::fill(frame->outlier.begin(), frame->outlier.end(), false);
  for (int k : sol->inliers) frame->map_points[index[k]] = matches[index[k]];
  frame->cam_from_world = sol->cam_from_world;
  int good = OptimizeFramePose(frame);
  if (good < kMinPnpInliers) return false;
  good = DropOutliers(frame);
  const OrbMatcher refine(0.9, true);
  if (good < kMinInliers) {
    int added = refine.SearchByProjection(frame, kf, FoundSet(*frame), 10, 100);
    if (added + good >= kMinInliers) {
      OptimizeFramePose(frame);
      good = DropOutliers(frame);
      if (good > 30 && good < kMinInliers) {
        added = refine.SearchByProjection(frame, kf, FoundSet(*frame), 3, 64);
        if (good + added >= kMinInliers) {
          OptimizeFramePose(frame);
          good = DropOutliers(frame);
        }
      }
    }
  }
  if (good < kMinInliers) return false;
  frame->reference_kf = kf;
  spdlog::info("relocalised frame {} against keyframe {} ({} inliers)", frame->id, kf->id(), good);
  return true;
}

KeyFrame* Relocalizer::Relocalize(Frame* frame, const Map& map,
                                  const std::optional<Eigen::Vector3d>& last_center,
                                  TrackOutput* out) {
  const std::vector<KeyFrame*> nearest = NearestKeyFrames(map, last_center);
  if (nearest.empty() && !source_) return nullptr;  // nothing to try: the frame is untouched
  for (KeyFrame* kf : nearest) {
    if (!kf->bad() && TryKeyFrame(frame, kf, out)) return kf;
  }
  if (source_) {
    const std::unordered_set<const KeyFrame*> tried(nearest.begin(), nearest.end());
    for (KeyFrame* kf : source_->Candidates(*frame, map)) {
      if (kf && !kf->bad() && !tried.count(kf) && TryKeyFrame(frame, kf, out)) return kf;
    }
  }
  frame->cam_from_world.reset();
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  return nullptr;
}

KeyFrame* Relocalizer::RelocalizeByPlace(Frame* frame, const Map& map, TrackOutput* out) {
  if (!source_) return nullptr;
  for (KeyFrame* kf : source_->Candidates(*frame, map)) {
    if (kf && !kf->bad() && TryKeyFrame(frame, kf, out)) return kf;
  }
  frame->cam_from_world.reset();
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  return nullptr;
}

}  // namespace abslam
