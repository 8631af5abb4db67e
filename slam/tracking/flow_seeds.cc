#include "slam/tracking/flow_seeds.h"

#include <algorithm>
#include <unordered_set>

#include "slam/map/descriptor.h"
#include "slam/map/keyframe.h"
#include "slam/match/flow_matcher.h"
#include "slam/match/orb_matcher.h"

namespace abslam {

FlowSeeds::FlowSeeds(const FlowSeedOptions& options, const PinholeCamera& camera, FlowMatcher* flow,
                     bool in_parallel)
    : options_(options), camera_(camera), flow_(flow), in_parallel_(in_parallel) {}

void FlowSeeds::Wait() const {
  if (pending_.valid()) pending_.get();
}

void FlowSeeds::Advance(const Frame& frame, const std::optional<Frame>& last, const Map* map) {
  Wait();
  const bool carried = !seeds_.empty() && kf_ && flow_->HasPrevious() && last &&
                       last->cam_from_world && frame_ == last->id && kf_->map() == map;
  if (!carried || kf_->bad()) {
    seeds_.clear();
    return;
  }
  // Seeded with the rotation-only (infinite-depth) homography between the two poses: under
  // shake the rotation carries most of the image motion, and the depths are unknown.
  const Eigen::Matrix3d r_cur_from_last =
      frame.cam_from_world->RotationMatrix() * last->cam_from_world->RotationMatrix().transpose();
  const Eigen::Matrix3d h = camera_.K() * r_cur_from_last * camera_.K().inverse();
  // A seed whose keyframe keypoint has a map point by now (local mapping triangulated it) can
  // never become a link (LinkAndPlant skips it): it is dropped before it costs a KLT track.
  seeds_.erase(std::remove_if(seeds_.begin(), seeds_.end(),
                              [&](const Seed& s) { return kf_->MapPointAt(s.kf_index); }),
               seeds_.end());
  std::vector<FlowQuery> queries;
  queries.reserve(seeds_.size());
  // The seeds' keyframe descriptors, for the snap test that spares a track its backward pass
  // (Flow.backwardSnapped 0); none when every track takes the backward check.
  const bool by_snap = !flow_->options().backward_snapped;
  cv::Mat seed_descriptors;
  if (by_snap) {
    seed_descriptors.create(static_cast<int>(seeds_.size()), kf_->descriptors.cols,
                            kf_->descriptors.type());
    for (size_t k = 0; k < seeds_.size(); ++k)
      kf_->descriptors.row(seeds_[k].kf_index).copyTo(seed_descriptors.row(static_cast<int>(k)));
  }
  for (const Seed& s : seeds_) {
    FlowQuery q{s.uv, s.uv};
    const Eigen::Vector2d un = camera_.Undistort({s.uv.x, s.uv.y});
    const Eigen::Vector3d x = h * Eigen::Vector3d(un.x(), un.y(), 1.0);
    if (x.z() > 0) {
      const Eigen::Vector2d uv = camera_.Distort(x.head<2>() / x.z());
      if (camera_.InImage(uv))
        q.uv_predicted = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    queries.push_back(q);
  }
  frame_ = frame.id;
  // The KLT needs only the matcher's two images and copies of the frame's keypoints; the map
  // (kf_'s map points, read above under the tracker's lock) is not touched.
  auto track = [this, queries = std::move(queries), keypoints = frame.keypoints,
                flow_only = frame.flow_only, descriptors = frame.descriptors,
                seed_descriptors = std::move(seed_descriptors), by_snap] {
    // A seed that ends on a real keypoint with an agreeing descriptor (the test of its link at
    // the next keyframe) is carried without the backward pass.
    const SnapConfirm agrees = [&](int query, int keypoint) {
      return !flow_only[keypoint] &&
             HammingDistance256(seed_descriptors.ptr<uint8_t>(query),
                                descriptors.ptr<uint8_t>(keypoint)) <= kThHigh;
    };
    std::vector<Seed> carried_seeds;
    for (const FlowMatch& m : flow_->Track(queries, keypoints, by_snap ? agrees : SnapConfirm())) {
      const bool real = m.keypoint >= 0 && !flow_only[m.keypoint];
      carried_seeds.push_back({seeds_[m.query].kf_index, m.uv_cur, real ? m.keypoint : -1});
    }
    seeds_.swap(carried_seeds);
  };
  if (in_parallel_) {
    pending_ = std::async(std::launch::async, std::move(track));
  } else {
    track();
  }
}

void FlowSeeds::LinkAndPlant(const Frame& frame, KeyFrame* kf, bool shaken) {
  Wait();
  if (!options_.enabled) return;
  // Links: one per keypoint on either side, both still without a map point, descriptors within
  // TH_HIGH (as the flow path's snaps).
  if (!seeds_.empty() && frame_ == frame.id && kf_ && !kf_->bad() && kf_->map() == kf->map()) {
    std::unordered_set<int> used;
    for (const Seed& s : seeds_) {
      if (s.snapped < 0 || kf->MapPointAt(s.snapped) || kf_->MapPointAt(s.kf_index)) continue;
      if (!used.insert(s.snapped).second) continue;
      if (HammingDistance256(kf_->descriptors.ptr<uint8_t>(s.kf_index),
                             kf->descriptors.ptr<uint8_t>(s.snapped)) > kThHigh) {
        continue;
      }
      kf->flow_links.emplace_back(s.snapped, s.kf_index);
    }
    if (!kf->flow_links.empty()) kf->flow_link_kf = kf_;
  }
  seeds_.clear();
  kf_ = nullptr;
  // New seeds only while the flow path runs: on calm frames the epipolar ORB search fills the
  // map, and AB mode then stays the baseline's code path.
  if (!shaken || options_.budget == 0) return;
  std::vector<cv::Point2f> uv;
  std::vector<float> score;
  std::vector<int> index;
  for (int i = 0; i < kf->N(); ++i) {
    if (frame.flow_only[i] || (frame.map_points[i] && !frame.outlier[i])) continue;
    uv.push_back(frame.keypoints[i].pt);
    score.push_back(frame.keypoints[i].response);
    index.push_back(i);
  }
  const std::vector<int> chosen =
      SelectSpreadPoints(uv, score, cv::Size(camera_.width, camera_.height), options_.budget);
  for (int c : chosen) seeds_.push_back({index[c], uv[c], -1});
  kf_ = kf;
  frame_ = frame.id;
}

}  // namespace abslam
