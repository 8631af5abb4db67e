// The trajectory figure of `abslam eval --plot`: top-down view of the ground truth against the
// aligned estimate (metres, in the plane of largest GT extent), lost frames marked, and the ATE
// along time. Reusable by suite reports.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "slam/eval/evaluate.h"
#include "slam/eval/trajectory.h"

namespace abslam::plot {

// The two dominant axes of a trajectory (principal components of its positions): axis1 the
// largest extent, signed so its largest component is positive; axis2 = up x axis1, so the view
// is from `up` and not mirrored. `up` is the plane normal, +z in z-up worlds and -y in
// camera-style (y down) worlds. Labels such as "x [m]", "-x [m]" or "along (0.71, 0, 0.71) [m]".
struct TopDownAxes {
  Eigen::Vector3d axis1 = Eigen::Vector3d::UnitX(), axis2 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::string label1, label2, view_from;  // view_from e.g. "+z"
};
TopDownAxes ChooseTopDownAxes(const eval::Trajectory& gt);

struct EvalPlotOptions {
  std::string title;  // first part of the figure title, e.g. the run name; may be empty
  int width_px = 1500, height_px = 650;
};

// Writes the PNG atomically. Throws InputError when it cannot be written.
void WriteEvalPlot(const eval::Trajectory& gt, const eval::EvalResult& result,
                   const std::filesystem::path& path, const EvalPlotOptions& options = {});

}  // namespace abslam::plot
