// Trajectory figure for `abslam eval --plot`.
#include "tools/plot/eval_plot.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tools/plot/plot.h"

namespace abslam::plot {
namespace {

std::string AxisLabel(const Eigen::Vector3d& axis) {
  static const char* kNames[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axis[k]) >= 0.985) return std::string(axis[k] > 0 ? "" : "-") + kNames[k] + " [m]";
  }
  char buf[96];
  std::snprintf(buf, sizeof(buf), "along (%.2f, %.2f, %.2f) [m]", axis.x(), axis.y(), axis.z());
  return buf;
}

Eigen::Vector3d SignFixed(const Eigen::Vector3d& v) {
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return v[k] < 0 ? Eigen::Vector3d(-v) : v;
}

}  // namespace

std::string DirectionName(const Eigen::Vector3d& v) {
  static const char* kNames[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(v[k]) >= 0.985) return std::string(v[k] > 0 ? "+" : "-") + kNames[k];
  }
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%.2f, %.2f, %.2f)", v.x(), v.y(), v.z());
  return buf;
}

TopDownAxes ChooseTopDownAxes(const eval::Trajectory& gt) {
  TopDownAxes axes;
  if (gt.size() >= 2) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Rigid3d& p : gt.world_from_cam) mean += p.translation;
    mean /= static_cast<double>(gt.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Rigid3d& p : gt.world_from_cam) {
      const Eigen::Vector3d d = p.translation - mean;
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.info() == Eigen::Success && eig.eigenvalues()[2] > 0.0) {
      // The normal of the plane is the least-spread direction. Its sign decides whether we look
      // from above or below: +z is up in z-up worlds (docs/formats.md#sequence-folder), -y in
      // camera-style worlds (y down, as KITTI and ORB-SLAM maps). Otherwise keep the solver's sign.
      Eigen::Vector3d up = eig.eigenvectors().col(0);
      if (std::abs(up.z()) >= std::abs(up.y()) && std::abs(up.z()) > 0.7) {
        up *= up.z() < 0 ? -1.0 : 1.0;
      } else if (std::abs(up.y()) > 0.7) {
        up *= up.y() > 0 ? -1.0 : 1.0;
      }
      axes.axis1 = SignFixed(eig.eigenvectors().col(2));
      axes.axis2 = up.cross(axes.axis1).normalized();  // right-handed: the view is from `up`
      axes.up = up;
    }
  }
  axes.label1 = AxisLabel(axes.axis1);
  axes.label2 = AxisLabel(axes.axis2);
  axes.view_from = DirectionName(axes.up);
  return axes;
}

void WriteEvalPlot(const eval::Trajectory& gt, const eval::EvalResult& r,
                   const std::filesystem::path& path, const EvalPlotOptions& options) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const TopDownAxes axes = ChooseTopDownAxes(gt);
  const double t0 = gt.empty() ? 0.0 : gt.timestamps_s.front();

  Series gt_line = LineSeries("ground truth", {}, {});
  gt_line.color = Color{0.1, 0.1, 0.1, 1.0};
  gt_line.line_width = 2.0;
  for (const Rigid3d& p : gt.world_from_cam) {
    gt_line.x.push_back(axes.axis1.dot(p.translation));
    gt_line.y.push_back(axes.axis2.dot(p.translation));
  }
  Series est_line =
      LineSeries(std::string("estimate (") + eval::AlignModeName(r.align) + "-aligned)", {}, {});
  est_line.color = PaletteColor(0);
  est_line.line_width = 1.6;
  Series ate_line = LineSeries("ATE per frame", {}, {});
  ate_line.color = PaletteColor(0);
  ate_line.line_width = 1.4;
  for (size_t k = 0; k < r.pair_est_position.size(); ++k) {
    if (k > 0 && r.pair_gt_index[k] > r.pair_gt_index[k - 1] + 1) {  // gap: do not bridge it
      est_line.x.push_back(nan);
      est_line.y.push_back(nan);
      ate_line.x.push_back(nan);
      ate_line.y.push_back(nan);
    }
    est_line.x.push_back(axes.axis1.dot(r.pair_est_position[k]));
    est_line.y.push_back(axes.axis2.dot(r.pair_est_position[k]));
    ate_line.x.push_back(r.pair_timestamp_s[k] - t0);
    ate_line.y.push_back(r.ate_errors_m[k]);
  }
  const std::string lost_label =
      "tracking lost (" + std::to_string(r.unmatched_gt_index.size()) + " GT poses unmatched)";
  Series lost_xy = ScatterSeries(lost_label, {}, {}, Marker::kCross);
  lost_xy.color = Color{0.85, 0.1, 0.1, 1.0};
  lost_xy.marker_size = 4.0;
  Series lost_t = lost_xy;
  for (size_t g : r.unmatched_gt_index) {
    lost_xy.x.push_back(gt_line.x[g]);
    lost_xy.y.push_back(gt_line.y[g]);
    lost_t.x.push_back(gt.timestamps_s[g] - t0);
    lost_t.y.push_back(0.0);
  }
  Series start = ScatterSeries("start", {}, {});
  start.color = PaletteColor(2);
  start.marker_size = 5.0;
  if (!gt_line.x.empty()) {
    start.x.push_back(gt_line.x.front());
    start.y.push_back(gt_line.y.front());
  }

  Figure fig;
  fig.width_px = options.width_px;
  fig.height_px = options.height_px;
  fig.cols = 2;
  fig.col_weights = {1.15, 1.0};
  char title[320];
  std::snprintf(title, sizeof(title),
                "%s%sATE rmse %.4g m (%.3g %% of %.1f m path), %s scale %.4g, completion %.1f %% "
                "(%zu/%zu)",
                options.title.c_str(), options.title.empty() ? "" : ": ", r.ate.rmse, r.ate_pct,
                r.path_length_m, eval::AlignModeName(r.align), r.scale, 100.0 * r.completion,
                r.n_pairs, r.n_gt);
  fig.title = title;

  Panel top;
  top.title = "Top-down view (plane of largest GT extent, seen from " + axes.view_from + ")";
  top.x_label = axes.label1;
  top.y_label = axes.label2;
  top.equal_aspect = true;
  top.series = {gt_line, est_line};
  if (!lost_xy.x.empty()) top.series.push_back(lost_xy);
  top.series.push_back(start);
  fig.panels.push_back(top);

  Panel ate;
  ate.title = "ATE along time";
  ate.x_label = "time since GT start [s]";
  ate.y_label = "position error [m]";
  ate.y_from_zero = true;
  ate.series = {ate_line};
  if (!lost_t.x.empty()) ate.series.push_back(lost_t);
  char rmse_label[64];
  std::snprintf(rmse_label, sizeof(rmse_label), "rmse %.4g m", r.ate.rmse);
  RefLine rmse_line;
  rmse_line.value = r.ate.rmse;
  rmse_line.label = rmse_label;
  ate.ref_lines.push_back(rmse_line);
  fig.panels.push_back(ate);
  WritePng(fig, path);
}

}  // namespace abslam::plot
