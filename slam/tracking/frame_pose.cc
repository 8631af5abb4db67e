#include "slam/tracking/frame_pose.h"

#include "slam/map/map_point.h"
#include "slam/optimize/pose_optimizer.h"

namespace abslam {

int OptimizeFramePose(Frame* frame) {
  std::vector<PoseObservation> obs;
  std::vector<int> index;
  obs.reserve(frame->N());
  for (int i = 0; i < frame->N(); ++i) {
    MapPoint* p = frame->map_points[i];
    if (p == nullptr) continue;
    const cv::KeyPoint& kp = frame->keypoints_un[i];
    PoseObservation o;
    o.p_in_world = p->position();
    o.uv = Eigen::Vector2d(kp.pt.x, kp.pt.y);
    o.inv_sigma2 = frame->pyramid->inv_sigma2[kp.octave];
    obs.push_back(o);
    index.push_back(i);
    frame->outlier[i] = false;
  }
  if (obs.size() < 3) return 0;
  const PoseOptimizerResult r = OptimizePose(frame->camera, *frame->cam_from_world, obs);
  if (!r.ok) return 0;
  frame->cam_from_world = r.cam_from_world;
  for (size_t k = 0; k < index.size(); ++k) frame->outlier[index[k]] = r.is_outlier[k];
  return r.num_inliers;
}

int DropOutliers(Frame* frame) {
  int n = 0;
  for (int i = 0; i < frame->N(); ++i) {
    if (!frame->map_points[i]) continue;
    if (frame->outlier[i]) {
      frame->map_points[i] = nullptr;
      frame->outlier[i] = false;
    } else {
      ++n;
    }
  }
  return n;
}

int DiscardOutliersFromView(Frame* frame) {
  int n_map = 0;
  for (int i = 0; i < frame->N(); ++i) {
    MapPoint* p = frame->map_points[i];
    if (!p) continue;
    if (frame->outlier[i]) {
      frame->map_points[i] = nullptr;
      frame->outlier[i] = false;
      p->track_in_view = false;
      p->last_frame_seen = frame->id;
    } else if (p->NumObservations() > 0) {
      ++n_map;
    }
  }
  return n_map;
}

}  // namespace abslam
