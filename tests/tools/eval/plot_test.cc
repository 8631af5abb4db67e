// Plot library: ticks, labels, multi-panel PNG output, and the top-down axis choice.
#include "tools/plot/plot.h"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "slam/util/error.h"
#include "tools/plot/eval_plot.h"

namespace abslam::plot {
namespace {

TEST(NiceTicks, StepsAreOneTwoFive) {
  const std::vector<double> t = NiceTicks(0.0, 10.0, 5);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 2.0);
  const std::vector<double> u = NiceTicks(-0.013, 0.071, 4);
  EXPECT_NEAR(u[1] - u[0], 0.02, 1e-15);
  EXPECT_GE(u.front(), -0.013);
  EXPECT_LE(u.back(), 0.071);
  EXPECT_TRUE(NiceTicks(1.0, 1.0).empty());
}

TEST(FormatTick, DecimalsFollowTheStep) {
  EXPECT_EQ(FormatTick(0.25, 0.25), "0.25");
  EXPECT_EQ(FormatTick(100.0, 50.0), "100");
  EXPECT_EQ(FormatTick(-1e-17, 0.5), "0.0");
  EXPECT_EQ(FormatTick(2e6, 1e6), "2e+06");
}

struct Png {
  int width = 0, height = 0;
  double non_white = 0.0;  // fraction of pixels that are not white
};

Png Load(const std::filesystem::path& path) {
  Png png;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) return png;
  png.width = cairo_image_surface_get_width(s);
  png.height = cairo_image_surface_get_height(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  size_t count = 0;
  for (int y = 0; y < png.height; ++y) {
    const uint32_t* row = reinterpret_cast<const uint32_t*>(data + y * stride);
    for (int x = 0; x < png.width; ++x) count += (row[x] & 0xFFFFFF) != 0xFFFFFF ? 1 : 0;
  }
  png.non_white = static_cast<double>(count) / (png.width * png.height);
  cairo_surface_destroy(s);
  return png;
}

TEST(WritePng, MultiPanelFigure) {
  Figure fig;
  fig.title = "two panels";
  fig.width_px = 900;
  fig.height_px = 700;
  fig.rows = 2;
  fig.cols = 1;
  Panel a;
  a.title = "sine";
  a.x_label = "t [s]";
  a.y_label = "v";
  Series s = LineSeries("sin", {}, {});
  Series c = LineSeries("cos", {}, {});
  c.style = SeriesStyle::kLineAndMarkers;
  for (int i = 0; i < 50; ++i) {
    s.x.push_back(0.1 * i);
    s.y.push_back(std::sin(0.1 * i));
    c.x.push_back(0.1 * i);
    c.y.push_back(i == 25 ? NAN : std::cos(0.1 * i));  // gap
  }
  a.series = {s, c};
  RefLine threshold;
  threshold.value = 0.5;
  threshold.label = "threshold";
  a.ref_lines.push_back(threshold);
  Panel b;
  b.equal_aspect = true;
  b.legend = LegendPosition::kBottomLeft;
  b.series.push_back(ScatterSeries("pts", {0, 1, 2}, {0, 1, 0}));
  fig.panels = {a, b};
  const auto path = std::filesystem::path(::testing::TempDir()) /
                    ("plot_test_multi_" + std::to_string(getpid()) + ".png");
  WritePng(fig, path);
  const Png png = Load(path);
  EXPECT_EQ(png.width, 900);
  EXPECT_EQ(png.height, 700);
  EXPECT_GT(png.non_white, 0.01);
  EXPECT_LT(png.non_white, 0.5);
  if (!::testing::Test::HasFailure()) std::filesystem::remove(path);
}

TEST(WritePng, LogAxisStressCurve) {
  // A stress-style curve: ATE against amplitude, log y, a vertical breakdown line.
  Figure fig;
  fig.title = "ATE against shake amplitude";
  fig.width_px = 800;
  fig.height_px = 500;
  Panel p;
  p.x_label = "shake amplitude";
  p.y_label = "ATE rmse [m]";
  p.log_y = true;
  Series orb = LineSeries("orb", {0, 0.5, 1, 2, 4}, {0.05, 0.07, 0.3, 4.0, 0.0});  // 0: not drawn
  orb.style = SeriesStyle::kLineAndMarkers;
  Series ab = LineSeries("ab", {0, 0.5, 1, 2, 4}, {0.04, 0.05, 0.06, 0.2, 1.5});
  ab.style = SeriesStyle::kLineAndMarkers;
  ab.marker = Marker::kSquare;
  p.series = {orb, ab};
  RefLine breakdown;
  breakdown.horizontal = false;
  breakdown.value = 1.5;
  breakdown.label = "orb breakdown";
  p.ref_lines.push_back(breakdown);
  fig.panels = {p};
  const auto path = std::filesystem::path(::testing::TempDir()) /
                    ("plot_test_log_" + std::to_string(getpid()) + ".png");
  WritePng(fig, path);
  const Png png = Load(path);
  EXPECT_EQ(png.width, 800);
  EXPECT_GT(png.non_white, 0.01);
  if (!::testing::Test::HasFailure()) std::filesystem::remove(path);
}

TEST(WritePng, InvalidFigureAndUnwritablePathThrow) {
  Figure fig;
  fig.rows = 1;
  fig.cols = 1;
  fig.panels.resize(2);
  EXPECT_THROW(WritePng(fig, "/tmp/never.png"), InputError);
  fig.panels.resize(1);
  fig.panels[0].series.push_back(LineSeries("bad", {1, 2}, {1}));
  EXPECT_THROW(fig.Check(), InputError);
  fig.panels[0].series.clear();
  EXPECT_THROW(WritePng(fig, "/nonexistent_dir_xyz/a.png"), InputError);
}

TEST(TopDownAxes, CameraStyleWorldSeenFromMinusY) {
  // Camera-style world: motion in x (lateral, small) and z (forward, large), y (down) nearly
  // constant. Seen from above (-y): z to the right, and x (the right-hand side) pointing down.
  eval::Trajectory gt;
  for (int i = 0; i < 100; ++i) {
    gt.Add(i, Rigid3d(Eigen::Quaterniond::Identity(),
                      Eigen::Vector3d(5.0 * std::sin(0.05 * i), 0.01 * (i % 3), -1.0 * i)));
  }
  const TopDownAxes axes = ChooseTopDownAxes(gt);
  EXPECT_GT(axes.axis1.z(), 0.99);
  EXPECT_LT(axes.axis2.x(), -0.99);
  EXPECT_EQ(axes.label1, "z [m]");
  EXPECT_EQ(axes.label2, "-x [m]");
  EXPECT_EQ(axes.view_from, "-y");
}

TEST(TopDownAxes, ZUpWorldSeenFromPlusZ) {
  eval::Trajectory gt;
  for (int i = 0; i < 100; ++i) {
    gt.Add(i, Rigid3d(Eigen::Quaterniond::Identity(),
                      Eigen::Vector3d(2.0 * i, 10.0 * std::sin(0.05 * i), 0.02 * (i % 2))));
  }
  const TopDownAxes axes = ChooseTopDownAxes(gt);
  EXPECT_EQ(axes.label1, "x [m]");
  EXPECT_EQ(axes.label2, "y [m]");
  EXPECT_EQ(axes.view_from, "+z");
}

}  // namespace
}  // namespace abslam::plot
