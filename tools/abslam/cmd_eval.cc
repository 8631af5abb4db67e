// abslam eval GT.txt EST.txt: evo-compatible ATE and RPE, completion against the run's frames
// (docs/evaluation.md; JSON in docs/formats.md#eval-json).
#include <cstdio>
#include <string>

#include "slam/eval/drift.h"
#include "slam/eval/evaluate.h"
#include "slam/eval/frames.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tools/abslam/command.h"
#include "tools/plot/eval_plot.h"

namespace abslam::cli {
namespace {

struct EvalArgs {
  std::string gt_path, est_path;
  std::string align = "sim3";
  double delta = 1.0;
  std::string delta_unit = "f";
  double max_diff_s = 0.01;
  double t_offset_s = 0.0;
  std::string json_path, plot_path;
  int segments = 0;                       // pairs per drift segment, 0 = no drift table
  std::string sequence_dir, frames_path;  // the frames the run was given (one or neither)
};

int RunEval(const EvalArgs& a) {
  eval::EvalOptions options;
  const auto mode = eval::ParseAlignMode(a.align);
  Require(mode.has_value(), "--align: expected sim3, se3 or none, got '" + a.align + "'");
  options.align = *mode;
  Require(a.delta_unit == "f" || a.delta_unit == "m",
          "--delta-unit: expected f (frames) or m (metres), got '" + a.delta_unit + "'");
  options.delta_unit = a.delta_unit == "f" ? eval::DeltaUnit::kFrames : eval::DeltaUnit::kMetres;
  options.delta = a.delta;
  options.max_diff_s = a.max_diff_s;
  options.t_offset_s = a.t_offset_s;
  if (!a.sequence_dir.empty())
    options.frame_timestamps_s = eval::SequenceFrameTimestamps(a.sequence_dir);
  if (!a.frames_path.empty()) options.frame_timestamps_s = eval::ReadFrameTimestamps(a.frames_path);
  options.Check();
  Require(a.segments == 0 || a.segments >= 2,
          "--segments: expected a number of pose pairs >= 2, got " + std::to_string(a.segments));
  const eval::Trajectory gt = eval::ReadTumTrajectory(a.gt_path);
  const eval::Trajectory est = eval::ReadTumTrajectory(a.est_path);
  const eval::EvalResult result = eval::EvaluateTrajectories(gt, est, options);
  std::fputs(eval::FormatTable(result).c_str(), stdout);
  if (a.segments > 0) {
    const auto drift = eval::SegmentDrifts(gt, est, result, static_cast<size_t>(a.segments));
    std::fputs(eval::FormatSegmentTable(drift).c_str(), stdout);
  }
  if (!a.json_path.empty()) WriteFileAtomic(a.json_path, eval::ToJson(result));
  if (!a.plot_path.empty()) {
    plot::EvalPlotOptions plot_options;
    plot_options.title = std::filesystem::path(a.est_path).filename().string();
    plot::WriteEvalPlot(gt, result, a.plot_path, plot_options);
  }
  return 0;
}

}  // namespace

Command AddEval(CLI::App& parent) {
  std::shared_ptr<EvalArgs> args;
  Command cmd =
      AddArgsCommand(parent, "eval",
                     "ATE and RPE of an estimated trajectory against ground truth (evo-compatible)",
                     RunEval, &args);
  cmd.app->add_option("gt", args->gt_path, "ground-truth trajectory, TUM format (metres)")
      ->required();
  cmd.app->add_option("est", args->est_path, "estimated trajectory, TUM format")->required();
  cmd.app->add_option("--align", args->align, "alignment: sim3 (with scale), se3 or none")
      ->capture_default_str();
  cmd.app->add_option("--delta", args->delta, "RPE pair spacing, in --delta-unit")
      ->capture_default_str();
  cmd.app
      ->add_option("--delta-unit", args->delta_unit, "RPE spacing unit: f (frames) or m (metres)")
      ->capture_default_str();
  cmd.app->add_option("--max-diff", args->max_diff_s, "association window in seconds")
      ->capture_default_str();
  cmd.app
      ->add_option("--t-offset", args->t_offset_s,
                   "seconds added to the estimate's timestamps before association (evo --t_offset)")
      ->capture_default_str();
  CLI::Option* sequence = cmd.app->add_option(
      "--sequence", args->sequence_dir,
      "the sequence folder the estimate was run on: completion counts tracked frames against its "
      "frames, and the ATE % path covers their span (needed when the ground truth's rate is above "
      "the camera's, as in TUM and EuRoC)");
  cmd.app
      ->add_option("--frames", args->frames_path,
                   "as --sequence, from a frame list: one timestamp in seconds per line (first "
                   "field; KITTI times.txt, TUM rgb.txt)")
      ->excludes(sequence);
  cmd.app->add_option("--json", args->json_path,
                      "write the results as JSON (docs/formats.md#eval-json)");
  cmd.app->add_option("--plot", args->plot_path, "write a PNG: top-down view and ATE along time");
  cmd.app->add_option("--segments", args->segments,
                      "also print the drift per segment of this many matched poses: local scale, "
                      "ATE and rotation drift (docs/evaluation.md#drift)");
  return cmd;
}

}  // namespace abslam::cli
