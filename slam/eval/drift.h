// Where the error of an evaluated trajectory grows: its matched pairs, after the evaluation's
// alignment, cut into consecutive segments. Per segment, the local scale separates scale drift
// (a monocular estimate's usual failure) from rotation drift; docs/evaluation.md#drift.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "slam/eval/evaluate.h"
#include "slam/eval/trajectory.h"

namespace abslam::eval {

struct SegmentDrift {
  size_t first_pair = 0, last_pair = 0;  // indices into the evaluation's pairs, inclusive
  double begin_s = 0.0, end_s = 0.0;     // their ground-truth timestamps
  double gt_length_m = 0.0;              // ground-truth path length over the segment's pairs
  // The aligned estimate's path length over gt_length_m: 1 without scale drift, below 1 where
  // the estimate's steps are short. 0 when the ground truth does not move in the segment.
  double local_scale = 0.0;
  double ate_rmse_m = 0.0;  // position error after the alignment, over the segment's pairs
  // The angle of (gt_first^-1 gt_last)^-1 (est_first^-1 est_last): the rotation the estimate
  // gains or loses over the segment (the alignment's rotation cancels).
  double rotation_drift_deg = 0.0;
};

// Segments of `length` consecutive pairs (length >= 2); a remainder of two or more pairs makes
// the last, shorter segment, one pair is joined to the segment before. `result` must come from
// EvaluateTrajectories(gt, est, ...).
std::vector<SegmentDrift> SegmentDrifts(const Trajectory& gt, const Trajectory& est,
                                        const EvalResult& result, size_t length);

// The table `abslam eval --segments` prints (a header line, one line per segment).
std::string FormatSegmentTable(const std::vector<SegmentDrift>& segments);

}  // namespace abslam::eval
