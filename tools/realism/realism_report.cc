// The realism report: the statistics and checks as JSON, the comparison plots as PNG (through
// tools/plot) and an HTML page that shows them.
#include <cmath>
#include <nlohmann/json.hpp>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tools/plot/plot.h"
#include "tools/realism/realism.h"

namespace abslam::realism {
namespace fs = std::filesystem;

namespace {

nlohmann::json StatsJson(const ImageStats& s) {
  nlohmann::json j;
  j["frames"] = s.frames;
  j["width"] = s.width;
  j["height"] = s.height;
  j["noise"] = {
      {"intensity", s.noise_intensity}, {"sigma", s.noise_sigma}, {"patches", s.noise_patches}};
  j["falloff"] = {{"radius", s.falloff_radius},
                  {"tracked", s.falloff},
                  {"corner", s.corner_falloff},
                  {"mean_image", s.mean_image_falloff}};
  j["gradient"] = {{"median", s.gradient_median},
                   {"p90", s.gradient_p90},
                   {"edges", s.gradient.edges},
                   {"fraction", s.gradient.counts}};
  j["spectrum"] = {{"slope", s.spectrum_slope}};
  j["brightness_change"] = {{"median", s.brightness_change_median},
                            {"p90", s.brightness_change_p90}};
  j["orb_response"] = {{"median", s.orb_response_median}, {"p90", s.orb_response_p90}};
  j["klt_survival"] = s.klt_survival;
  return j;
}

plot::Series Steps(const std::string& label, const Histogram& h, bool log_x) {
  std::vector<double> x, y;
  for (size_t i = 0; i < h.counts.size(); ++i) {
    x.push_back(log_x ? std::log10(std::sqrt(h.edges[i] * h.edges[i + 1]))
                      : 0.5 * (h.edges[i] + h.edges[i + 1]));
    y.push_back(h.counts[i]);
  }
  return plot::LineSeries(label, x, y);
}

std::vector<double> Log10(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v) out.push_back(x > 0 ? std::log10(x) : NAN);
  return out;
}

}  // namespace

std::string ReportJson(const ImageStats& r, const ImageStats& ref, const std::vector<Check>& checks,
                       const std::string& rendered_name, const std::string& reference_name) {
  nlohmann::json j;
  j["rendered"] = StatsJson(r);
  j["rendered"]["name"] = rendered_name;
  j["reference"] = StatsJson(ref);
  j["reference"]["name"] = reference_name;
  nlohmann::json cs = nlohmann::json::array();
  int passed = 0;
  for (const Check& c : checks) {
    cs.push_back({{"statistic", c.statistic},
                  {"value", c.value},
                  {"reference", c.reference},
                  {"tolerance", c.tolerance},
                  {"pass", c.pass}});
    passed += c.pass ? 1 : 0;
  }
  j["checks"] = cs;
  j["passed"] = passed;
  j["total"] = checks.size();
  return j.dump(2) + "\n";
}

void WriteReport(const fs::path& out_dir, const ImageStats& r, const ImageStats& ref,
                 const std::vector<Check>& checks, const std::string& rendered_name,
                 const std::string& reference_name) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir.string() + ": cannot create the folder (" + ec.message() + ")");
  WriteFileAtomic(out_dir / "realism.json",
                  ReportJson(r, ref, checks, rendered_name, reference_name));
  const std::string a = "rendered", b = "reference";
  plot::Figure fig;
  fig.title = "realism: " + rendered_name + " against " + reference_name;
  fig.width_px = 1500;
  fig.height_px = 1350;
  fig.rows = 3;
  fig.cols = 3;
  {
    plot::Panel p;
    p.title = "noise sigma against intensity (flat patches)";
    p.x_label = "grey level";
    p.y_label = "sigma (grey levels)";
    p.y_from_zero = true;
    auto series = [](const std::string& l, const ImageStats& s) {
      std::vector<double> x, y;
      for (size_t i = 0; i < s.noise_sigma.size(); ++i)
        if (s.noise_patches[i] >= 30) {
          x.push_back(s.noise_intensity[i]);
          y.push_back(s.noise_sigma[i]);
        }
      plot::Series ser = plot::LineSeries(l, x, y);
      ser.style = plot::SeriesStyle::kLineAndMarkers;
      return ser;
    };
    p.series = {series(a, r), series(b, ref)};
    fig.panels.push_back(p);
  }
  {
    plot::Panel p;
    p.title = "radial falloff (solid: tracked points; dashed: mean image)";
    p.x_label = "radius / corner radius";
    p.y_label = "brightness / centre";
    plot::Series m1 = plot::LineSeries("", r.falloff_radius, r.mean_image_falloff);
    plot::Series m2 = plot::LineSeries("", ref.falloff_radius, ref.mean_image_falloff);
    m1.dashed = m2.dashed = true;
    m1.color = plot::PaletteColor(0);
    m2.color = plot::PaletteColor(1);
    p.series = {plot::LineSeries(a, r.falloff_radius, r.falloff),
                plot::LineSeries(b, ref.falloff_radius, ref.falloff), m1, m2};
    fig.panels.push_back(p);
  }
  {
    plot::Panel p;
    p.title = "gradient magnitude (Sobel 3x3)";
    p.x_label = "magnitude";
    p.y_label = "fraction (log10)";
    plot::Series s1 = Steps(a, r.gradient, false), s2 = Steps(b, ref.gradient, false);
    s1.y = Log10(s1.y);
    s2.y = Log10(s2.y);
    p.series = {s1, s2};
    fig.panels.push_back(p);
  }
  {
    plot::Panel p;
    p.title = "power spectrum (slope " + std::to_string(r.spectrum_slope).substr(0, 5) + " / " +
              std::to_string(ref.spectrum_slope).substr(0, 5) + ")";
    p.x_label = "log10 cycles per pixel";
    p.y_label = "log10 power";
    p.series = {plot::LineSeries(a, Log10(r.spectrum_freq), Log10(r.spectrum_power)),
                plot::LineSeries(b, Log10(ref.spectrum_freq), Log10(ref.spectrum_power))};
    fig.panels.push_back(p);
  }
  {
    plot::Panel p;
    p.title = "frame-to-frame |change of mean brightness|";
    p.x_label = "pair";
    p.y_label = "grey levels";
    p.y_from_zero = true;
    auto idx = [](size_t n) {
      std::vector<double> x(n);
      for (size_t i = 0; i < n; ++i) x[i] = double(i);
      return x;
    };
    p.series = {plot::LineSeries(a, idx(r.brightness_change.size()), r.brightness_change),
                plot::LineSeries(b, idx(ref.brightness_change.size()), ref.brightness_change)};
    fig.panels.push_back(p);
  }
  {
    plot::Panel p;
    p.title = "ORB keypoint response (Harris score)";
    p.x_label = "log10 response";
    p.y_label = "fraction";
    p.series = {Steps(a, r.orb_response, true), Steps(b, ref.orb_response, true)};
    fig.panels.push_back(p);
  }
  {
    plot::Panel p;
    p.title = "KLT forward-backward survival";
    p.x_label = "0 = rendered, 1 = reference";
    p.y_label = "fraction surviving";
    p.y_min = 0.0;
    p.y_max = 1.0;
    p.x_min = -0.5;
    p.x_max = 1.5;
    plot::Series s1 = plot::ScatterSeries(a, {0.0}, {r.klt_survival});
    plot::Series s2 = plot::ScatterSeries(b, {1.0}, {ref.klt_survival}, plot::Marker::kSquare);
    s1.marker_size = s2.marker_size = 8;
    p.series = {s1, s2};
    fig.panels.push_back(p);
  }
  plot::WritePng(fig, out_dir / "realism.png");
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>realism report</title>\n"
      "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
      "td,th{border:1px solid #aaa;padding:4px 8px;text-align:right}.fail{color:#b00}"
      ".pass{color:#070}</style></head><body>\n";
  html += "<h1>Realism: " + rendered_name + " against " + reference_name + "</h1>\n";
  html += "<p>Statistics and tolerances as in docs/camera.md. " + std::to_string(r.frames) +
          " rendered frames (" + std::to_string(r.width) + "x" + std::to_string(r.height) + "), " +
          std::to_string(ref.frames) + " reference frames (" + std::to_string(ref.width) + "x" +
          std::to_string(ref.height) +
          ").</p>\n<table><tr><th>statistic</th><th>rendered</th>"
          "<th>reference</th><th>tolerance</th><th>result</th></tr>\n";
  for (const Check& c : checks) {
    char row[512];
    std::snprintf(row, sizeof row,
                  "<tr><td style=\"text-align:left\">%s</td><td>%.4g</td><td>%.4g</td><td>%s</td>"
                  "<td class=\"%s\">%s</td></tr>\n",
                  c.statistic.c_str(), c.value, c.reference, c.tolerance.c_str(),
                  c.pass ? "pass" : "fail", c.pass ? "within" : "outside");
    html += row;
  }
  html +=
      "</table>\n<p><img src=\"realism.png\" alt=\"plots\" style=\"max-width:100%\"></p>\n"
      "<p>Data: realism.json.</p></body></html>\n";
  WriteFileAtomic(out_dir / "realism.html", html);
}

}  // namespace abslam::realism
