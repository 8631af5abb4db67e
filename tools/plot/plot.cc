// Cairo rendering of plot::Figure: layout, axes, ticks, series, legend. One file over 500
// lines: every part draws through the same private layout types (Box, Range, Mapping) and text
// and marker helpers, which a split would have to publish in an internal header for this one
// caller; the public surface is plot.h.
#include "tools/plot/plot.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

// Fontconfig (used by cairo's text) keeps process-lifetime caches that LeakSanitizer reports;
// they are not leaks of this program. Only read when built with -fsanitize=address.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

namespace abslam::plot {
namespace {

constexpr const char* kFont = "DejaVu Sans";

struct Box {
  double x = 0, y = 0, w = 0, h = 0;
};

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Valid() const { return lo <= hi; }
};

void SetColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void SetFont(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double TextWidth(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Draws text with its anchor at (x, y): ax, ay in [0, 1] pick left/centre/right, top/middle/bottom.
void DrawText(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = TextWidth(cr, s);
  const double h = fe.ascent + fe.descent;
  cairo_move_to(cr, x - ax * w, y - ay * h + fe.ascent);
  cairo_show_text(cr, s.c_str());
}

void DrawMarker(cairo_t* cr, Marker m, double x, double y, double r) {
  switch (m) {
    case Marker::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      cairo_fill(cr);
      break;
    case Marker::kSquare:
      cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r);
      cairo_fill(cr);
      break;
    case Marker::kTriangle:
      cairo_move_to(cr, x, y - r * 1.2);
      cairo_line_to(cr, x + r * 1.1, y + r * 0.8);
      cairo_line_to(cr, x - r * 1.1, y + r * 0.8);
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
    case Marker::kCross:
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      cairo_stroke(cr);
      break;
    case Marker::kPlus:
      cairo_move_to(cr, x - r, y);
      cairo_line_to(cr, x + r, y);
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x, y + r);
      cairo_stroke(cr);
      break;
  }
}

void Pad(Range& r, double fraction) {
  if (!r.Valid()) {
    r.lo = 0.0;
    r.hi = 1.0;
    return;
  }
  double span = r.hi - r.lo;
  if (span <= 0.0) {
    span = std::max(std::abs(r.lo) * 0.1, 1e-9);
    r.lo -= span;
    r.hi += span;
    return;
  }
  r.lo -= fraction * span;
  r.hi += fraction * span;
}

// Maps data to pixels inside the plot box.
// With log_y the y range is kept in log10 units and non-positive values map to NaN.
struct Mapping {
  Box box;
  Range x, y;
  bool log_y = false;
  double TY(double v) const {
    if (!log_y) return v;
    return v > 0.0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
  }
  double X(double v) const { return box.x + (v - x.lo) / (x.hi - x.lo) * box.w; }
  double Y(double v) const { return box.y + box.h - (TY(v) - y.lo) / (y.hi - y.lo) * box.h; }
};

bool Drawable(const Mapping& m, double x, double y) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(m.TY(y));
}

Mapping ComputeMapping(const Panel& p, const Box& plot_box) {
  Mapping m;
  m.box = plot_box;
  m.log_y = p.log_y;
  for (const Series& s : p.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!Drawable(m, s.x[i], s.y[i])) continue;
      m.x.Add(s.x[i]);
      m.y.Add(m.TY(s.y[i]));
    }
  }
  for (const RefLine& l : p.ref_lines) {
    if (l.horizontal) {
      m.y.Add(m.TY(l.value));
    } else {
      m.x.Add(l.value);
    }
  }
  const bool from_zero = p.y_from_zero && !p.log_y;
  if (from_zero) m.y.Add(0.0);
  Pad(m.x, 0.03);
  Pad(m.y, 0.05);
  if (from_zero && m.y.lo < 0.0 && m.y.lo + 0.05 * (m.y.hi - m.y.lo) >= 0.0) m.y.lo = 0.0;
  if (p.x_min) m.x.lo = *p.x_min;
  if (p.x_max) m.x.hi = *p.x_max;
  if (p.y_min && std::isfinite(m.TY(*p.y_min))) m.y.lo = m.TY(*p.y_min);
  if (p.y_max && std::isfinite(m.TY(*p.y_max))) m.y.hi = m.TY(*p.y_max);
  if (!(m.x.hi > m.x.lo)) m.x.hi = m.x.lo + 1.0;
  if (!(m.y.hi > m.y.lo)) m.y.hi = m.y.lo + 1.0;
  if (p.equal_aspect) {
    const double sx = plot_box.w / (m.x.hi - m.x.lo);
    const double sy = plot_box.h / (m.y.hi - m.y.lo);
    const double s = std::min(sx, sy);
    const double cx = 0.5 * (m.x.lo + m.x.hi), cy = 0.5 * (m.y.lo + m.y.hi);
    m.x.lo = cx - 0.5 * plot_box.w / s;
    m.x.hi = cx + 0.5 * plot_box.w / s;
    m.y.lo = cy - 0.5 * plot_box.h / s;
    m.y.hi = cy + 0.5 * plot_box.h / s;
  }
  return m;
}

Color SeriesColor(const Series& s, size_t index) {
  return s.color ? *s.color : PaletteColor(static_cast<int>(index));
}

void DrawSeries(cairo_t* cr, const Series& s, const Color& color, const Mapping& m) {
  SetColor(cr, color);
  cairo_set_line_width(cr, s.line_width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (s.dashed) {
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0);
  }
  const size_t n = std::min(s.x.size(), s.y.size());
  if (s.style != SeriesStyle::kScatter) {
    bool pen_down = false;
    for (size_t i = 0; i < n; ++i) {
      if (!Drawable(m, s.x[i], s.y[i])) {
        pen_down = false;
        continue;
      }
      if (pen_down) {
        cairo_line_to(cr, m.X(s.x[i]), m.Y(s.y[i]));
      } else {
        cairo_move_to(cr, m.X(s.x[i]), m.Y(s.y[i]));
        pen_down = true;
      }
    }
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  if (s.style != SeriesStyle::kLine) {
    cairo_set_line_width(cr, std::max(1.0, 0.6 * s.line_width));
    for (size_t i = 0; i < n; ++i) {
      if (!Drawable(m, s.x[i], s.y[i])) continue;
      DrawMarker(cr, s.marker, m.X(s.x[i]), m.Y(s.y[i]), s.marker_size);
    }
  }
}

// Number of series points whose pixel position falls inside the box.
size_t PointsInside(const Panel& p, const Mapping& m, double x0, double y0, double w, double h) {
  size_t count = 0;
  for (const Series& s : p.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double px = m.X(s.x[i]), py = m.Y(s.y[i]);
      if (px >= x0 && px <= x0 + w && py >= y0 && py <= y0 + h) ++count;
    }
  }
  return count;
}

// Where the legend goes: its box and how many data points it hides.
struct LegendLayout {
  std::vector<size_t> items;  // series with a label
  double x0 = 0, y0 = 0, w = 0, h = 0, row = 0, sample = 26.0, pad = 6.0;
  size_t covered = 0;
};

LegendLayout LayoutLegend(cairo_t* cr, const Panel& p, const Mapping& m, double font) {
  LegendLayout l;
  if (p.legend == LegendPosition::kNone) return l;
  for (size_t i = 0; i < p.series.size(); ++i) {
    if (!p.series[i].label.empty()) l.items.push_back(i);
  }
  if (l.items.empty()) return l;
  SetFont(cr, font * 0.9);
  double text_w = 0.0;
  for (size_t i : l.items) text_w = std::max(text_w, TextWidth(cr, p.series[i].label));
  l.row = font * 1.35;
  l.w = l.pad * 3 + l.sample + text_w;
  l.h = l.pad * 2 + l.row * l.items.size();
  const Box& box = m.box;
  auto place = [&](LegendPosition pos) {
    const bool right = pos == LegendPosition::kTopRight || pos == LegendPosition::kBottomRight;
    const bool top = pos == LegendPosition::kTopRight || pos == LegendPosition::kTopLeft;
    l.x0 = right ? box.x + box.w - l.w - 8 : box.x + 8;
    l.y0 = top ? box.y + 8 : box.y + box.h - l.h - 8;
    l.covered = PointsInside(p, m, l.x0, l.y0, l.w, l.h);
  };
  if (p.legend != LegendPosition::kBest) {
    place(p.legend);
    return l;
  }
  LegendPosition best = LegendPosition::kTopRight;
  size_t best_covered = std::numeric_limits<size_t>::max();
  for (LegendPosition c : {LegendPosition::kTopRight, LegendPosition::kTopLeft,
                           LegendPosition::kBottomRight, LegendPosition::kBottomLeft}) {
    place(c);
    if (l.covered < best_covered) {
      best_covered = l.covered;
      best = c;
    }
  }
  place(best);
  return l;
}

void DrawLegend(cairo_t* cr, const Panel& p, const LegendLayout& l, double font) {
  if (l.items.empty()) return;
  const std::vector<size_t>& items = l.items;
  const double x0 = l.x0, y0 = l.y0, w = l.w, h = l.h, row = l.row, sample = l.sample, pad = l.pad;
  SetFont(cr, font * 0.9);
  cairo_rectangle(cr, x0, y0, w, h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (size_t k = 0; k < items.size(); ++k) {
    const Series& s = p.series[items[k]];
    const double cy = y0 + pad + row * (k + 0.5);
    const double sx = x0 + pad;
    SetColor(cr, SeriesColor(s, items[k]));
    cairo_set_line_width(cr, s.line_width);
    if (s.style != SeriesStyle::kScatter) {
      if (s.dashed) {
        const double dash[] = {6.0, 4.0};
        cairo_set_dash(cr, dash, 2, 0);
      }
      cairo_move_to(cr, sx, cy);
      cairo_line_to(cr, sx + sample, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    if (s.style != SeriesStyle::kLine) {
      cairo_set_line_width(cr, std::max(1.0, 0.6 * s.line_width));
      DrawMarker(cr, s.marker, sx + sample / 2, cy, std::max(s.marker_size, 3.0));
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    DrawText(cr, s.label, sx + sample + pad, cy, 0.0, 0.5);
  }
}

// Tick values for a log axis whose range is [lo, hi] in log10 units: decades, plus 2 and 5
// multiples when fewer than three decades are visible.
std::vector<double> LogTicks(double lo, double hi) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo) return ticks;
  const bool dense = hi - lo < 3.0;
  for (int k = static_cast<int>(std::floor(lo)); k <= static_cast<int>(std::ceil(hi)); ++k) {
    for (double mult : {1.0, 2.0, 5.0}) {
      if (mult != 1.0 && !dense) continue;
      const double v = mult * std::pow(10.0, k);
      const double lv = std::log10(v);
      if (lv >= lo - 1e-12 && lv <= hi + 1e-12) ticks.push_back(v);
    }
  }
  return ticks;
}

void DrawAxes(cairo_t* cr, const Panel& p, const Mapping& m, double font) {
  const Box& b = m.box;
  const std::vector<double> xt = NiceTicks(m.x.lo, m.x.hi, std::max(3, static_cast<int>(b.w / 90)));
  const std::vector<double> yt =
      m.log_y ? LogTicks(m.y.lo, m.y.hi)
              : NiceTicks(m.y.lo, m.y.hi, std::max(3, static_cast<int>(b.h / 60)));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  cairo_set_line_width(cr, 1.0);
  if (p.grid) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    for (double v : xt) {
      cairo_move_to(cr, std::round(m.X(v)) + 0.5, b.y);
      cairo_line_to(cr, std::round(m.X(v)) + 0.5, b.y + b.h);
    }
    for (double v : yt) {
      cairo_move_to(cr, b.x, std::round(m.Y(v)) + 0.5);
      cairo_line_to(cr, b.x + b.w, std::round(m.Y(v)) + 0.5);
    }
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  SetFont(cr, font * 0.85);
  for (double v : xt) {
    cairo_move_to(cr, std::round(m.X(v)) + 0.5, b.y + b.h);
    cairo_line_to(cr, std::round(m.X(v)) + 0.5, b.y + b.h + 5);
    cairo_stroke(cr);
    DrawText(cr, FormatTick(v, xstep), m.X(v), b.y + b.h + 7, 0.5, 0.0);
  }
  for (double v : yt) {
    cairo_move_to(cr, b.x - 5, std::round(m.Y(v)) + 0.5);
    cairo_line_to(cr, b.x, std::round(m.Y(v)) + 0.5);
    cairo_stroke(cr);
    DrawText(cr, FormatTick(v, m.log_y ? v : ystep), b.x - 8, m.Y(v), 1.0, 0.5);
  }
  cairo_rectangle(cr, b.x + 0.5, b.y + 0.5, b.w, b.h);
  cairo_stroke(cr);
}

void DrawPanel(cairo_t* cr, const Panel& p, const Box& cell, double font) {
  const double top = p.title.empty() ? 12.0 : font * 2.2;
  const Box plot_box{cell.x + font * 5.6, cell.y + top, cell.w - font * 5.6 - font * 1.2,
                     cell.h - top - font * 3.8};
  if (plot_box.w < 10 || plot_box.h < 10) return;
  Mapping m = ComputeMapping(p, plot_box);
  LegendLayout legend = LayoutLegend(cr, p, m, font);
  if (legend.covered > 0 && p.legend == LegendPosition::kBest && !p.y_max && !p.equal_aspect &&
      legend.h + 24 < plot_box.h / 2) {
    // Make headroom above the data for the legend.
    m.y.hi = m.y.lo + (m.y.hi - m.y.lo) * plot_box.h / (plot_box.h - legend.h - 16);
    legend = LayoutLegend(cr, p, m, font);
  }
  DrawAxes(cr, p, m, font);
  cairo_save(cr);
  cairo_rectangle(cr, plot_box.x, plot_box.y, plot_box.w, plot_box.h);
  cairo_clip(cr);
  for (const RefLine& l : p.ref_lines) {
    SetColor(cr, l.color);
    cairo_set_line_width(cr, 1.2);
    if (l.dashed) {
      const double dash[] = {5.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
    }
    if (l.horizontal) {
      cairo_move_to(cr, plot_box.x, m.Y(l.value));
      cairo_line_to(cr, plot_box.x + plot_box.w, m.Y(l.value));
    } else {
      cairo_move_to(cr, m.X(l.value), plot_box.y);
      cairo_line_to(cr, m.X(l.value), plot_box.y + plot_box.h);
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (!l.label.empty()) {
      SetFont(cr, font * 0.8);
      if (l.horizontal) {
        DrawText(cr, l.label, plot_box.x + 4, m.Y(l.value) - 2, 0.0, 1.0);
      } else {
        DrawText(cr, l.label, m.X(l.value) + 4, plot_box.y + 4, 0.0, 0.0);
      }
    }
  }
  for (size_t i = 0; i < p.series.size(); ++i) {
    DrawSeries(cr, p.series[i], SeriesColor(p.series[i], i), m);
  }
  cairo_restore(cr);
  DrawLegend(cr, p, legend, font);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  if (!p.title.empty()) {
    SetFont(cr, font * 1.1, true);
    DrawText(cr, p.title, plot_box.x + plot_box.w / 2, cell.y + font * 0.5, 0.5, 0.0);
  }
  SetFont(cr, font);
  if (!p.x_label.empty()) {
    DrawText(cr, p.x_label, plot_box.x + plot_box.w / 2, plot_box.y + plot_box.h + font * 2.2, 0.5,
             0.0);
  }
  if (!p.y_label.empty()) {
    cairo_save(cr);
    cairo_translate(cr, cell.x + font * 0.4, plot_box.y + plot_box.h / 2);
    cairo_rotate(cr, -M_PI / 2);
    DrawText(cr, p.y_label, 0, 0, 0.5, 0.0);
    cairo_restore(cr);
  }
}

}  // namespace

Series LineSeries(std::string label, std::vector<double> x, std::vector<double> y) {
  Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

Series ScatterSeries(std::string label, std::vector<double> x, std::vector<double> y,
                     Marker marker) {
  Series s = LineSeries(std::move(label), std::move(x), std::move(y));
  s.style = SeriesStyle::kScatter;
  s.marker = marker;
  return s;
}

Color PaletteColor(int index) {
  static const Color kPalette[] = {{0.122, 0.467, 0.706, 1}, {1.000, 0.498, 0.055, 1},
                                   {0.173, 0.627, 0.173, 1}, {0.839, 0.153, 0.157, 1},
                                   {0.580, 0.404, 0.741, 1}, {0.549, 0.337, 0.294, 1},
                                   {0.890, 0.467, 0.761, 1}, {0.498, 0.498, 0.498, 1},
                                   {0.737, 0.741, 0.133, 1}, {0.090, 0.745, 0.812, 1}};
  const int n = static_cast<int>(sizeof(kPalette) / sizeof(kPalette[0]));
  return kPalette[((index % n) + n) % n];
}

void Figure::Check() const {
  Require(width_px >= 100 && height_px >= 100 && width_px <= 20000 && height_px <= 20000,
          "plot: figure size must be within 100..20000 px");
  Require(rows >= 1 && cols >= 1, "plot: rows and cols must be >= 1");
  Require(panels.size() <= static_cast<size_t>(rows * cols), "plot: more panels than rows * cols");
  Require(col_weights.empty() || col_weights.size() == static_cast<size_t>(cols),
          "plot: col_weights needs one weight per column");
  for (double w : col_weights) Require(w > 0.0, "plot: col_weights must be positive");
  for (const Panel& p : panels) {
    for (const Series& s : p.series) {
      Require(s.x.size() == s.y.size(),
              "plot: series '" + s.label + "' has x and y of different length");
    }
  }
  Require(font_size > 4.0, "plot: font_size must be > 4 px");
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * mag;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int k = 0; k < 1000; ++k) {
    double v = first + k * step;
    if (v > hi + 1e-9 * step) break;
    if (std::abs(v) < 1e-9 * step) v = 0.0;
    ticks.push_back(v);
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  char buf[64];
  if (std::abs(value) < 1e-12 * std::max(1.0, std::abs(step))) value = 0.0;
  const double big = std::max(std::abs(value), std::abs(step));
  if (big >= 1e6 || (step > 0 && step < 1e-4)) {
    std::snprintf(buf, sizeof(buf), "%.3g", value);
    return buf;
  }
  int decimals = 0;
  while (decimals < 6) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
    ++decimals;
  }
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

void WritePng(const Figure& figure, const std::filesystem::path& path) {
  figure.Check();
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, figure.width_px, figure.height_px),
      &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> ctx(cairo_create(surface.get()),
                                                         &cairo_destroy);
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double font = figure.font_size;
  double y0 = 0.0;
  if (!figure.title.empty()) {
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    SetFont(cr, font * 1.3, true);
    DrawText(cr, figure.title, figure.width_px / 2.0, font * 0.6, 0.5, 0.0);
    y0 = font * 2.6;
  }
  std::vector<double> weights = figure.col_weights;
  if (weights.empty()) weights.assign(figure.cols, 1.0);
  double total = 0.0;
  for (double w : weights) total += w;
  const double cell_h = (figure.height_px - y0) / figure.rows;
  for (size_t k = 0; k < figure.panels.size(); ++k) {
    const int row = static_cast<int>(k) / figure.cols, col = static_cast<int>(k) % figure.cols;
    double x = 0.0;
    for (int c = 0; c < col; ++c) x += weights[c] / total * figure.width_px;
    const Box cell{x, y0 + row * cell_h, weights[col] / total * figure.width_px, cell_h};
    DrawPanel(cr, figure.panels[k], cell, font);
  }
  cairo_surface_flush(surface.get());
  WriteAtomicWith(path, [&](const std::filesystem::path& tmp) {
    const cairo_status_t st = cairo_surface_write_to_png(surface.get(), tmp.c_str());
    Require(st == CAIRO_STATUS_SUCCESS,
            path.string() + ": cannot write PNG (" + cairo_status_to_string(st) + ")");
  });
}

}  // namespace abslam::plot
