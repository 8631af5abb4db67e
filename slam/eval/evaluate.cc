// evo-compatible evaluation: evo_ape/evo_rpe tum GT EST -as (docs/evaluation.md), plus completion.
#include "slam/eval/evaluate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "slam/util/error.h"

namespace abslam::eval {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string Range(const Trajectory& t) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%zu poses, %.6f .. %.6f s", t.size(), t.timestamps_s.front(),
                t.timestamps_s.back());
  return buf;
}

void RequireNotEmpty(const Trajectory& t, const char* role) {
  Require(!t.empty(), std::string(role) + " trajectory " + t.name +
                          ": no poses (the file is empty or has only comments)");
}

void ComputeRpe(const Trajectory& gt, const std::vector<Rigid3d>& est_aligned,
                const EvalOptions& options, EvalResult& r) {
  r.rpe_pairs = SelectRpePairs(est_aligned, options.delta, options.delta_unit);
  for (const auto& [i, j] : r.rpe_pairs) {
    const Rigid3d e =
        RelativePoseError(gt.world_from_cam[r.pair_gt_index[i]],
                          gt.world_from_cam[r.pair_gt_index[j]], est_aligned[i], est_aligned[j]);
    r.rpe_trans_errors_m.push_back(e.translation.norm());
    r.rpe_rot_errors_deg.push_back(RotationAngleRad(e.rotation) * kRadToDeg);
  }
  r.rpe_trans = ComputeStats(r.rpe_trans_errors_m);
  r.rpe_rot_deg = ComputeStats(r.rpe_rot_errors_deg);
  if (r.rpe_pairs.empty()) {
    spdlog::warn("RPE: no pose pairs {} {} apart on the estimate; RPE is undefined", options.delta,
                 options.delta_unit == DeltaUnit::kFrames ? "frames" : "m");
  }
}

// Completion and path length against the given frames: a frame counts as tracked when an
// estimate pose of a matched pair lies within max_diff_s of it.
void CountFrames(const Trajectory& gt, const Trajectory& est, const EvalOptions& options,
                 EvalResult& r) {
  const std::vector<double>& frames = options.frame_timestamps_s;
  std::vector<double> tracked;  // estimate stamps of the matched pairs, on the frames' clock
  tracked.reserve(r.pair_est_index.size());
  for (size_t e : r.pair_est_index) tracked.push_back(est.timestamps_s[e] + options.t_offset_s);
  std::sort(tracked.begin(), tracked.end());
  tracked.erase(std::unique(tracked.begin(), tracked.end()), tracked.end());
  const Association a = AssociateByTimestamp(frames, tracked, options.max_diff_s, 0.0);
  std::vector<size_t> frame_index = a.gt_index;
  std::sort(frame_index.begin(), frame_index.end());
  frame_index.erase(std::unique(frame_index.begin(), frame_index.end()), frame_index.end());
  r.counted_frames = true;
  r.n_frames = frames.size();
  r.n_tracked_frames = frame_index.size();
  r.path_length_m = PathLengthBetween(gt, frames.front() - options.max_diff_s,
                                      frames.back() + options.max_diff_s);
}

// Without the frames, the ground truth's poses stand for them: say so when its rate is well above
// the estimate's (a 100-200 Hz motion-capture file against a 30 Hz camera).
void WarnOnDenseGroundTruth(const Trajectory& gt, const Trajectory& est) {
  const double gt_step = MedianTimeStep(gt.timestamps_s);
  const double est_step = MedianTimeStep(est.timestamps_s);
  if (gt_step <= 0.0 || est_step <= 0.0 || gt_step * 1.5 > est_step) return;
  spdlog::warn(
      "ground truth {} has a pose every {:.4f} s, the estimate {} one every {:.4f} s: completion "
      "counts against the ground truth's poses and the ATE % path covers all of it; give the "
      "frames with --sequence DIR or --frames FILE",
      gt.name, gt_step, est.name, est_step);
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string StatsJson(const ErrorStats& s) {
  auto f = [&](double v) { return s.count == 0 ? std::string("null") : Number(v); };
  return "{\"rmse\": " + f(s.rmse) + ", \"mean\": " + f(s.mean) + ", \"median\": " + f(s.median) +
         ", \"std\": " + f(s.std) + ", \"min\": " + f(s.min) + ", \"max\": " + f(s.max) + "}";
}

}  // namespace

void EvalOptions::Check() const {
  Require(std::isfinite(max_diff_s) && max_diff_s >= 0.0,
          "--max-diff must be a non-negative number of seconds, got " + std::to_string(max_diff_s));
  if (delta_unit == DeltaUnit::kFrames) {
    Require(delta >= 1.0 && std::floor(delta) == delta && delta < 1e9,
            "--delta with --delta-unit f must be a whole number of frames >= 1, got " +
                std::to_string(delta));
  } else {
    Require(
        std::isfinite(delta) && delta > 0.0,
        "--delta with --delta-unit m must be a positive distance, got " + std::to_string(delta));
  }
  Require(std::isfinite(t_offset_s), "--t-offset must be a finite number of seconds");
  Require(min_pairs >= 1, "min_pairs must be at least 1");
  for (size_t i = 0; i < frame_timestamps_s.size(); ++i) {
    Require(std::isfinite(frame_timestamps_s[i]) &&
                (i == 0 || frame_timestamps_s[i] > frame_timestamps_s[i - 1]),
            "frame timestamps must be finite and strictly increasing (frame " + std::to_string(i) +
                ")");
  }
}

EvalResult EvaluateTrajectories(const Trajectory& gt, const Trajectory& est,
                                const EvalOptions& options) {
  options.Check();
  RequireNotEmpty(gt, "ground-truth");
  RequireNotEmpty(est, "estimated");
  const Association assoc = AssociateByTimestamp(gt.timestamps_s, est.timestamps_s,
                                                 options.max_diff_s, options.t_offset_s);
  Require(assoc.size() > 0, "no overlapping timestamps: no pose of " + est.name + " (" +
                                Range(est) + ") is within --max-diff " +
                                Number(options.max_diff_s) + " s of a pose of " + gt.name + " (" +
                                Range(gt) + ")");
  Require(assoc.size() >= options.min_pairs,
          "only " + std::to_string(assoc.size()) + " matched pose pair(s) between " + gt.name +
              " and " + est.name + " within --max-diff " + Number(options.max_diff_s) +
              " s; at least " + std::to_string(options.min_pairs) + " are needed");

  EvalResult r;
  r.n_gt = gt.size();
  r.n_est = est.size();
  r.n_pairs = assoc.size();
  r.align = options.align;
  r.pair_gt_index = assoc.gt_index;
  r.pair_est_index = assoc.est_index;
  if (options.frame_timestamps_s.empty()) {
    r.n_frames = r.n_gt;
    r.n_tracked_frames = r.n_pairs;
    r.path_length_m = PathLength(gt);
    WarnOnDenseGroundTruth(gt, est);
  } else {
    CountFrames(gt, est, options, r);
  }
  r.completion = static_cast<double>(r.n_tracked_frames) / static_cast<double>(r.n_frames);

  std::vector<Eigen::Vector3d> est_positions, gt_positions;
  for (size_t k = 0; k < assoc.size(); ++k) {
    r.pair_timestamp_s.push_back(gt.timestamps_s[assoc.gt_index[k]]);
    gt_positions.push_back(gt.world_from_cam[assoc.gt_index[k]].translation);
    est_positions.push_back(est.world_from_cam[assoc.est_index[k]].translation);
  }
  if (options.align != AlignMode::kNone) {
    const UmeyamaResult u =
        UmeyamaAlign(est_positions, gt_positions, options.align == AlignMode::kSim3);
    r.gt_from_est = u.target_from_source;
    r.alignment_degenerate = u.degenerate;
    if (u.degenerate) {
      spdlog::warn(
          "alignment: the matched positions are (nearly) collinear; the rotation about "
          "that line is not determined (evo refuses this input)");
    }
  }
  r.scale = r.gt_from_est.scale;

  std::vector<Rigid3d> est_aligned;
  est_aligned.reserve(assoc.size());
  for (size_t k = 0; k < assoc.size(); ++k) {
    est_aligned.push_back(r.gt_from_est.Apply(est.world_from_cam[assoc.est_index[k]]));
    r.pair_est_position.push_back(est_aligned.back().translation);
    r.pair_gt_position.push_back(gt_positions[k]);
    r.ate_errors_m.push_back((gt_positions[k] - est_aligned.back().translation).norm());
  }
  r.ate = ComputeStats(r.ate_errors_m);
  r.ate_pct = r.path_length_m > 0.0 ? 100.0 * r.ate.rmse / r.path_length_m : 0.0;
  ComputeRpe(gt, est_aligned, options, r);

  std::vector<bool> matched(gt.size(), false);
  for (size_t g : assoc.gt_index) matched[g] = true;
  for (size_t g = 0; g < gt.size(); ++g) {
    if (!matched[g]) r.unmatched_gt_index.push_back(g);
  }
  return r;
}

std::string ToJson(const EvalResult& r) {
  std::string s = "{";
  s += "\"n_gt\": " + std::to_string(r.n_gt);
  s += ", \"n_est\": " + std::to_string(r.n_est);
  s += ", \"n_pairs\": " + std::to_string(r.n_pairs);
  s += ", \"n_frames\": " + std::to_string(r.n_frames);
  s += ", \"completion\": " + Number(r.completion);
  s += ", \"align\": \"" + std::string(AlignModeName(r.align)) + "\"";
  s += ", \"scale\": " + Number(r.scale);
  s += ", \"path_length_m\": " + Number(r.path_length_m);
  s += ",\n \"ate\": " + StatsJson(r.ate);
  s += ",\n \"ate_pct\": " + Number(r.ate_pct);
  s += ",\n \"rpe_trans\": " + StatsJson(r.rpe_trans);
  s += ",\n \"rpe_rot_deg\": " + StatsJson(r.rpe_rot_deg);
  s += "}\n";
  return s;
}

std::string FormatTable(const EvalResult& r) {
  std::ostringstream out;
  char buf[256];
  if (r.counted_frames) {
    std::snprintf(buf, sizeof(buf),
                  "pairs %zu of %zu GT poses, %zu estimated poses; tracked %zu of %zu frames "
                  "(completion %.1f %%)\n",
                  r.n_pairs, r.n_gt, r.n_est, r.n_tracked_frames, r.n_frames, 100.0 * r.completion);
  } else {
    std::snprintf(buf, sizeof(buf),
                  "pairs %zu of %zu GT poses (completion %.1f %%), %zu estimated poses\n",
                  r.n_pairs, r.n_gt, 100.0 * r.completion, r.n_est);
  }
  out << buf;
  std::snprintf(buf, sizeof(buf), "align %s, scale %.6g, GT path length %.3f m%s\n",
                AlignModeName(r.align), r.scale, r.path_length_m,
                r.counted_frames ? " (over the frames' span)" : "");
  out << buf;
  std::snprintf(buf, sizeof(buf), "%-16s %10s %10s %10s %10s %10s %10s %6s\n", "", "rmse", "mean",
                "median", "std", "min", "max", "n");
  out << buf;
  auto row = [&](const char* name, const ErrorStats& s) {
    if (s.count == 0) {
      std::snprintf(buf, sizeof(buf), "%-16s %10s\n", name, "n/a (no pairs)");
    } else {
      std::snprintf(buf, sizeof(buf), "%-16s %10.6f %10.6f %10.6f %10.6f %10.6f %10.6f %6zu\n",
                    name, s.rmse, s.mean, s.median, s.std, s.min, s.max, s.count);
    }
    out << buf;
  };
  row("ATE [m]", r.ate);
  row("RPE trans [m]", r.rpe_trans);
  row("RPE rot [deg]", r.rpe_rot_deg);
  std::snprintf(buf, sizeof(buf), "ATE %.4f %% of the GT path\n", r.ate_pct);
  out << buf;
  return out.str();
}

}  // namespace abslam::eval
