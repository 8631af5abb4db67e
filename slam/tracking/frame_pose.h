// Pose-only optimisation of a frame against its matched map points (ORB-SLAM3's
// PoseOptimization through slam/optimize), used by every tracking step. cam_from_world.
#pragma once

#include "slam/map/frame.h"

namespace abslam {

// Optimises frame->cam_from_world from the matched map points (undistorted pixels, weight
// 1/sigma2 of the octave) and sets frame->outlier. Returns the number of inliers (0 when
// fewer than 3 matches).
int OptimizeFramePose(Frame* frame);

// Unmatches the points OptimizeFramePose marked as outliers (clearing the marks) and returns
// the number of matches left.
int DropOutliers(Frame* frame);

// ORB-SLAM3's outlier discard after a tracking step: as DropOutliers, and the dropped points
// also leave this frame's view (not in view, last seen now, so the local-map search skips
// them). Returns the matches left to map points with observations, the count the tracking
// steps compare with their thresholds.
int DiscardOutliersFromView(Frame* frame);

}  // namespace abslam
