#include "slam/tracking/local_map_search.h"

#include <map>

#include "slam/map/keyframe.h"
#include "slam/map/map_point.h"
#include "slam/match/orb_matcher.h"
#include "slam/tracking/frame_pose.h"

namespace abslam {

namespace {

// Unmatches the frame's points that mapping marked bad and calls f on each other match.
template <class F>
void ForEachGoodMatch(Frame* frame, F f) {
  for (int i = 0; i < frame->N(); ++i) {
    MapPoint* p = frame->map_points[i];
    if (!p) continue;
    if (p->bad()) {
      frame->map_points[i] = nullptr;
      continue;
    }
    f(p);
  }
}

}  // namespace

void LocalMapSearch::Set(std::vector<KeyFrame*> keyframes, std::vector<MapPoint*> points) {
  keyframes_ = std::move(keyframes);
  points_ = std::move(points);
}

void LocalMapSearch::Clear() {
  keyframes_.clear();
  points_.clear();
}

KeyFrame* LocalMapSearch::UpdateKeyFrames(Frame* frame) {
  std::map<KeyFrame*, int, ById> counter;
  ForEachGoodMatch(frame, [&](MapPoint* p) {
    for (auto& [kf, idx] : p->observations()) counter[kf]++;
  });
  if (counter.empty()) return nullptr;
  keyframes_.clear();
  int max_count = 0;
  KeyFrame* best = nullptr;
  for (auto& [kf, c] : counter) {
    if (kf->bad()) continue;
    if (c > max_count) {
      max_count = c;
      best = kf;
    }
    keyframes_.push_back(kf);
    kf->track_reference_for_frame = frame->id;
  }
  const size_t n_first = keyframes_.size();
  constexpr size_t kMaxLocalKeyFrames = 80;
  for (size_t k = 0; k < n_first && keyframes_.size() < kMaxLocalKeyFrames; ++k) {
    KeyFrame* kf = keyframes_[k];
    for (KeyFrame* n : kf->GetBestCovisibles(10)) {
      if (!n->bad() && n->track_reference_for_frame != frame->id) {
        keyframes_.push_back(n);
        n->track_reference_for_frame = frame->id;
        break;
      }
    }
    for (KeyFrame* c : kf->children()) {
      if (!c->bad() && c->track_reference_for_frame != frame->id) {
        keyframes_.push_back(c);
        c->track_reference_for_frame = frame->id;
        break;
      }
    }
    KeyFrame* parent = kf->parent();
    if (parent && !parent->bad() && parent->track_reference_for_frame != frame->id) {
      keyframes_.push_back(parent);
      parent->track_reference_for_frame = frame->id;
    }
  }
  if (best) frame->reference_kf = best;
  return best;
}

void LocalMapSearch::UpdatePoints(const Frame& frame) {
  points_.clear();
  for (KeyFrame* kf : keyframes_) {
    for (MapPoint* p : kf->map_points()) {
      if (!p || p->bad() || p->track_reference_for_frame == frame.id) continue;
      points_.push_back(p);
      p->track_reference_for_frame = frame.id;
    }
  }
}

void LocalMapSearch::SearchPoints(Frame* frame, double th) {
  ForEachGoodMatch(frame, [&](MapPoint* p) {
    p->IncreaseVisible();
    p->last_frame_seen = frame->id;
    p->track_in_view = false;
  });
  int n_to_match = 0;
  for (MapPoint* p : points_) {
    if (p->last_frame_seen == frame->id || p->bad()) continue;
    if (IsInFrustum(*frame, p, 0.5)) {
      p->IncreaseVisible();
      ++n_to_match;
    }
  }
  if (n_to_match == 0) return;
  OrbMatcher(0.8, true).SearchByProjection(frame, points_, th);
}

LocalMapSearch::Result LocalMapSearch::Track(Frame* frame, double th) {
  Result r;
  r.reference = UpdateKeyFrames(frame);
  UpdatePoints(*frame);
  SearchPoints(frame, th);
  OptimizeFramePose(frame);
  for (int i = 0; i < frame->N(); ++i) {
    MapPoint* p = frame->map_points[i];
    if (!p || frame->outlier[i]) continue;
    p->IncreaseFound();
    if (p->NumObservations() > 0) ++r.inliers;
  }
  return r;
}

}  // namespace abslam
