// Trajectory evaluation as `abslam eval` reports it (docs/evaluation.md, JSON in
// docs/formats.md#eval-json): association, alignment, ATE and RPE, completion, and the JSON/table
// output. Ground-truth units are metres; the
// estimate's units are arbitrary (sim3 alignment recovers its scale). Called in-process by suite.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "slam/eval/alignment.h"
#include "slam/eval/metrics.h"
#include "slam/eval/trajectory.h"
#include "slam/geometry/rigid3.h"

namespace abslam::eval {

struct EvalOptions {
  AlignMode align = AlignMode::kSim3;  // sim3 (monocular scale), se3 or none
  double delta = 1.0;                  // RPE pair spacing, in delta_unit
  DeltaUnit delta_unit = DeltaUnit::kFrames;
  double max_diff_s = 0.01;  // association window, |dt| <= max_diff_s
  double t_offset_s = 0.0;   // added to the estimate's timestamps before association
  size_t min_pairs = 3;      // fewer matched pairs is an input error
  // The frames the run was given (seconds, ascending, on the ground truth's clock; see
  // frames.h). Completion then counts tracked frames against them and the path length covers
  // their span. Empty: every ground-truth pose stands for a frame (this project's sequences
  // record ground truth at the frame rate), and a warning is logged when the ground truth's rate
  // is well above the estimate's.
  std::vector<double> frame_timestamps_s;
  void Check() const;  // throws InputError naming the flag
};

struct EvalResult {
  size_t n_gt = 0, n_est = 0, n_pairs = 0;
  bool counted_frames = false;  // EvalOptions::frame_timestamps_s was given
  size_t n_frames = 0;          // the frames given, or n_gt without them
  size_t n_tracked_frames = 0;  // frames with a matched estimate pose (n_pairs without frames)
  double completion = 0.0;      // n_tracked_frames / n_frames
  AlignMode align = AlignMode::kSim3;
  double scale = 1.0;                 // scale applied to the estimate (1 unless sim3)
  double path_length_m = 0.0;         // of the ground truth over the frames' span (all of it
                                      // without frames)
  ErrorStats ate;                     // metres, position error after alignment
  double ate_pct = 0.0;               // 100 * ate.rmse / path_length_m (0 when the path is 0)
  ErrorStats rpe_trans;               // metres per pair, not divided by delta
  ErrorStats rpe_rot_deg;             // degrees per pair
  Sim3d gt_from_est;                  // the alignment applied to the estimate
  bool alignment_degenerate = false;  // see UmeyamaResult::degenerate (evo would refuse)

  // Per matched pair k, in evo's order.
  std::vector<size_t> pair_gt_index, pair_est_index;
  std::vector<double> pair_timestamp_s;                              // ground-truth stamp
  std::vector<Eigen::Vector3d> pair_gt_position, pair_est_position;  // estimate aligned
  std::vector<double> ate_errors_m;
  // RPE pairs (indices into the matched pairs) and their errors.
  std::vector<std::pair<size_t, size_t>> rpe_pairs;
  std::vector<double> rpe_trans_errors_m, rpe_rot_errors_deg;
  // Ground-truth poses with no estimate pair (tracking lost or not initialised), ascending.
  std::vector<size_t> unmatched_gt_index;
};

// Throws InputError (message names the trajectory and what is missing) when a trajectory is
// empty, no timestamps overlap within max_diff_s, or fewer than min_pairs pairs match.
// RPE statistics have count 0 when no pair is `delta` apart (e.g. delta longer than the path).
EvalResult EvaluateTrajectories(const Trajectory& gt, const Trajectory& est,
                                const EvalOptions& options = {});

// The eval JSON object (docs/formats.md#eval-json), keys in that order. RPE stats with count 0 are
// written as null.
std::string ToJson(const EvalResult& result);

// Short human-readable table (several lines, ends with a newline).
std::string FormatTable(const EvalResult& result);

}  // namespace abslam::eval
