// Small plotting library over cairo for report figures: line and scatter series on axes with
// ticks, labels, legend and title; several panels in one PNG. Data units are whatever the caller
// plots (metres, seconds, degrees); sizes in pixels. Used by `abslam eval`, `suite` and `stress`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace abslam::plot {

struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;  // each in [0, 1]
};

// A qualitative palette (matplotlib "tab10"-like). Index wraps around.
Color PaletteColor(int index);

enum class SeriesStyle { kLine, kScatter, kLineAndMarkers };
enum class Marker { kCircle, kSquare, kCross, kPlus, kTriangle };

struct Series {
  std::string label;         // shown in the legend; empty = not listed
  std::vector<double> x, y;  // same length; non-finite values break a line (gap) or are skipped
  SeriesStyle style = SeriesStyle::kLine;
  std::optional<Color> color;  // unset = palette colour by series index in its panel
  double line_width = 1.5;
  bool dashed = false;
  Marker marker = Marker::kCircle;
  double marker_size = 3.0;  // half-width in pixels
};

// Shorthands that avoid long aggregate initialisers.
Series LineSeries(std::string label, std::vector<double> x, std::vector<double> y);
Series ScatterSeries(std::string label, std::vector<double> x, std::vector<double> y,
                     Marker marker = Marker::kCircle);

// A horizontal (y = value) or vertical (x = value) reference line, e.g. a threshold.
struct RefLine {
  bool horizontal = true;
  double value = 0.0;
  std::string label;  // drawn next to the line; empty = none
  Color color{0.4, 0.4, 0.4, 1.0};
  bool dashed = true;
};

// kBest: the corner that covers the fewest data points.
enum class LegendPosition { kNone, kTopRight, kTopLeft, kBottomRight, kBottomLeft, kBest };

struct Panel {
  std::string title;
  std::string x_label, y_label;
  std::vector<Series> series;
  std::vector<RefLine> ref_lines;
  // Limits; unset = data range with a small margin (and y including 0 when `y_from_zero`).
  std::optional<double> x_min, x_max, y_min, y_max;
  bool y_from_zero = false;
  bool equal_aspect = false;  // one data unit is the same length on both axes (maps, top views)
  bool log_y = false;         // logarithmic y axis; values <= 0 are not drawn
  bool grid = true;
  LegendPosition legend = LegendPosition::kBest;
};

struct Figure {
  std::string title;  // above all panels; empty = none
  int width_px = 1200, height_px = 600;
  int rows = 1, cols = 1;           // panels fill the grid row-major
  std::vector<double> col_weights;  // relative column widths; empty = equal
  std::vector<Panel> panels;
  double font_size = 13.0;  // base text size in pixels; titles are larger
  void Check() const;       // throws InputError on an impossible layout
};

// Renders the figure and writes it as PNG, atomically. Throws InputError when the file cannot
// be written or the figure is invalid (Figure::Check).
void WritePng(const Figure& figure, const std::filesystem::path& path);

// "Nice" tick positions (1, 2, 5 x 10^k steps) covering [lo, hi] with about `target` ticks.
// Returned ticks lie inside [lo, hi]. Exposed for tests and for callers that align axes.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

// Tick label text: shortest fixed-point form for the step size, e.g. "0.25", "100", "1e+06".
std::string FormatTick(double value, double step);

}  // namespace abslam::plot
