#include "tools/suite/stress.h"

#include "tools/suite/aggregate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace abslam::suite {
using nlohmann::json;

std::vector<Job> MakeStressJobs(const SuiteInput& input, const std::vector<double>& amplitudes,
                                const std::vector<SystemSpec>& systems, int seeds,
                                std::optional<double> duration_s, double exposure_ms) {
  std::vector<Job> jobs;
  // A sequence takes seeds 0..N-1 of the vibration; a scenario with N > 1 is generated with
  // --seed 0..N-1 (N = 1 keeps the file's own seed), so one chaotic run does not decide alone.
  const int n_seeds = std::max(1, seeds);
  for (double a : amplitudes) {
    for (int s = 0; s < n_seeds; ++s) {
      Job base;
      base.input = input;
      base.amplitude = a;
      if (input.is_sequence || n_seeds > 1) base.seed = s;
      base.duration_s = duration_s;
      base.exposure_ms = exposure_ms;
      for (const auto& sys : systems) AddSystemJobs(base, sys, &jobs);
    }
  }
  return jobs;
}

json SummarizeStress(const std::vector<Record>& records, const std::vector<double>& amplitudes,
                     const std::vector<std::string>& modes, const std::string& unit,
                     const SuccessCriterion& criterion) {
  json summary = {
      {"unit", unit},
      {"success",
       {{"min_completion", criterion.min_completion}, {"max_ate_pct", criterion.max_ate_pct}}},
      {"rows", json::array()},
      {"breakdown", json::object()}};
  for (const auto& m : modes) summary["breakdown"][m] = nullptr;
  for (double a : amplitudes) {
    json row = {{"amplitude", a}, {"modes", json::object()}};
    for (const auto& m : modes) {
      std::vector<double> completion, ate, rpe, x_extract;
      int runs = 0, ok = 0;
      for (const auto& r : records) {
        if (r.value("mode", "") != m || !r.contains("amplitude") ||
            r["amplitude"].get<double>() != a)
          continue;
        ++runs;
        const double c =
            std::isfinite(RecordNumber(r, "completion")) ? RecordNumber(r, "completion") : 0.0;
        completion.push_back(c);
        // Error figures of a failed run cover its tracked part; shown, and it counts as not
        // holding.
        const double e = RecordNumber(r, "ate_pct");
        ate.push_back(e);
        rpe.push_back(RecordNumber(r, "rpe_trans", "rmse"));
        x_extract.push_back(RecordNumber(r, "x_extract", "cpu_median"));
        // By the criterion alone: a run under the suite's 0.9 completion (status `failed`) holds
        // when the user's bound is lower.
        if (IsSuccess(r, criterion)) ++ok;
      }
      double mean_c = 0;
      for (double c : completion) mean_c += c;
      mean_c = runs ? mean_c / runs : std::nan("");
      const double ate_med = SpreadOf(ate).median;
      // A system breaks at an amplitude where its runs (repeats and seeds) do not hold: mean
      // completion under the criterion's, a success rate under 1/2, or median ATE beyond the
      // criterion's (failed runs counting as unbounded error).
      const bool broken = runs > 0 && (mean_c < criterion.min_completion || ok * 2 < runs ||
                                       !(ate_med <= criterion.max_ate_pct));
      row["modes"][m] = {
          {"completion", NumberOrNull(mean_c)},
          {"runs", runs},
          {"runs_ok", ok},
          {"success_rate", runs ? json(static_cast<double>(ok) / runs) : json(nullptr)},
          {"ate_pct", NumberOrNull(ate_med)},
          {"rpe", NumberOrNull(SpreadOf(rpe).median)},
          {"cpu_x_extract", NumberOrNull(SpreadOf(x_extract).median)},
          {"broken", broken}};
      if (broken && summary["breakdown"][m].is_null()) summary["breakdown"][m] = a;
    }
    summary["rows"].push_back(row);
  }
  const json& b = summary["breakdown"];
  if (b.contains("orb") && b.contains("ab")) {
    if (b["orb"].is_number() && b["ab"].is_number() && b["orb"].get<double>() > 0) {
      summary["ab_over_orb"] = b["ab"].get<double>() / b["orb"].get<double>();
    } else {
      summary["ab_over_orb"] = nullptr;
    }
  }
  return summary;
}

namespace {

const char* kModeColor[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};

std::string F(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

std::string Tick(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", std::round(v * 1000) / 1000);
  return buf;
}

size_t MaxLength(const std::vector<std::string>& names) {
  size_t n = 0;
  for (const std::string& name : names) n = std::max(n, name.size());
  return n;
}

// One panel at (x0, y0) of size w x h; values as [mode][amplitude index].
void Panel(std::ostringstream& s, double x0, double y0, double w, double h,
           const std::string& title, const std::vector<double>& xs,
           const std::vector<std::vector<double>>& ys, double y_max,
           const std::vector<std::string>& modes, double ref, const std::string& ref_label,
           const std::string& x_label) {
  const double x_lo = xs.front(), x_hi = xs.back() > xs.front() ? xs.back() : xs.front() + 1;
  auto px = [&](double x) { return x0 + (x - x_lo) / (x_hi - x_lo) * w; };
  auto py = [&](double y) { return y0 + h - std::clamp(y / y_max, 0.0, 1.05) * h; };
  s << "<text x='" << F(x0 + w / 2) << "' y='" << F(y0 - 12)
    << "' text-anchor='middle' font-size='15'>" << title << "</text>";
  s << "<rect x='" << F(x0) << "' y='" << F(y0) << "' width='" << F(w) << "' height='" << F(h)
    << "' fill='none' stroke='#444'/>";
  for (int i = 0; i <= 4; ++i) {
    const double v = y_max * i / 4;
    s << "<line x1='" << F(x0) << "' x2='" << F(x0 + w) << "' y1='" << F(py(v)) << "' y2='"
      << F(py(v)) << "' stroke='#ddd'/><text x='" << F(x0 - 6) << "' y='" << F(py(v) + 4)
      << "' text-anchor='end' font-size='11'>" << Tick(v) << "</text>";
  }
  for (double x : xs) {
    s << "<line x1='" << F(px(x)) << "' x2='" << F(px(x)) << "' y1='" << F(y0) << "' y2='"
      << F(y0 + h) << "' stroke='#eee'/><text x='" << F(px(x)) << "' y='" << F(y0 + h + 15)
      << "' text-anchor='middle' font-size='11'>" << Tick(x) << "</text>";
  }
  s << "<text x='" << F(x0 + w / 2) << "' y='" << F(y0 + h + 32)
    << "' text-anchor='middle' font-size='12'>" << x_label << "</text>";
  s << "<line x1='" << F(x0) << "' x2='" << F(x0 + w) << "' y1='" << F(py(ref)) << "' y2='"
    << F(py(ref)) << "' stroke='#888' stroke-dasharray='5,4'/><text x='" << F(x0 + w - 4) << "' y='"
    << F(py(ref) - 4) << "' text-anchor='end' font-size='11' fill='#666'>" << ref_label
    << "</text>";
  // The legend goes to the corner where it hides the fewest curve samples (points and 8 samples
  // along each segment): the curves usually start together at one corner.
  const double legend_w = 24.0 + 42.0 + 8.0 * MaxLength(modes),
               legend_h = 8.0 + 16.0 * modes.size();
  struct Corner {
    double x, y;
  };
  const Corner corners[] = {{x0 + w - legend_w - 6, y0 + 6},
                            {x0 + w - legend_w - 6, y0 + h - legend_h - 6},
                            {x0 + 6, y0 + h - legend_h - 6},
                            {x0 + 6, y0 + 6}};
  Corner legend = corners[0];
  int least = std::numeric_limits<int>::max();
  for (const Corner& c : corners) {
    int hidden = 0;
    auto count = [&](double x, double y) {
      hidden += (x >= c.x - 4 && x <= c.x + legend_w + 4 && y >= c.y - 4 && y <= c.y + legend_h + 4)
                    ? 1
                    : 0;
    };
    for (size_t m = 0; m < modes.size(); ++m) {
      for (size_t i = 0; i < xs.size(); ++i) {
        if (!std::isfinite(ys[m][i])) continue;
        count(px(xs[i]), py(ys[m][i]));
        if (i + 1 < xs.size() && std::isfinite(ys[m][i + 1])) {
          for (int k = 1; k < 8; ++k) {
            const double t = k / 8.0;
            count(px(xs[i]) + t * (px(xs[i + 1]) - px(xs[i])),
                  py(ys[m][i]) + t * (py(ys[m][i + 1]) - py(ys[m][i])));
          }
        }
      }
    }
    if (hidden < least) {
      least = hidden;
      legend = c;
    }
  }
  for (size_t m = 0; m < modes.size(); ++m) {
    const char* color = kModeColor[m % 4];
    std::string path;
    for (size_t i = 0; i < xs.size(); ++i) {
      const double y = ys[m][i];
      if (!std::isfinite(y)) continue;
      path += (path.empty() ? "M" : " L") + F(px(xs[i])) + "," + F(py(y));
      s << "<circle cx='" << F(px(xs[i])) << "' cy='" << F(py(y)) << "' r='3.5' fill='" << color
        << "'/>";
    }
    if (!path.empty())
      s << "<path d='" << path << "' fill='none' stroke='" << color << "' stroke-width='2'/>";
  }
  s << "<rect x='" << F(legend.x) << "' y='" << F(legend.y) << "' width='" << F(legend_w)
    << "' height='" << F(legend_h) << "' fill='white' fill-opacity='0.85' stroke='#bbb'/>";
  for (size_t m = 0; m < modes.size(); ++m) {
    const char* color = kModeColor[m % 4];
    const double row_y = legend.y + 12 + 16 * m;
    s << "<line x1='" << F(legend.x + 8) << "' x2='" << F(legend.x + 32) << "' y1='" << F(row_y)
      << "' y2='" << F(row_y) << "' stroke='" << color << "' stroke-width='2'/><text x='"
      << F(legend.x + 38) << "' y='" << F(row_y + 4) << "' font-size='12'>" << modes[m]
      << "</text>";
  }
}

}  // namespace

SuccessCriterion CriterionOf(const json& summary) {
  SuccessCriterion c;
  if (!summary.is_object() || !summary.contains("success")) return c;
  const json& s = summary["success"];
  c.min_completion = s.value("min_completion", c.min_completion);
  c.max_ate_pct = s.value("max_ate_pct", c.max_ate_pct);
  return c;
}

std::string StressSvg(const json& summary, const std::vector<std::string>& modes) {
  const SuccessCriterion criterion = CriterionOf(summary);
  const double min_completion = criterion.min_completion, max_ate_pct = criterion.max_ate_pct;
  std::vector<double> xs;
  std::vector<std::vector<double>> completion(modes.size()), ate(modes.size());
  double ate_max = max_ate_pct * 1.5;
  for (const auto& row : summary["rows"]) {
    xs.push_back(row["amplitude"].get<double>());
    for (size_t m = 0; m < modes.size(); ++m) {
      const json& cell = row["modes"].contains(modes[m]) ? row["modes"][modes[m]] : json::object();
      const json c = cell.value("completion", json(nullptr));
      const json a = cell.value("ate_pct", json(nullptr));
      completion[m].push_back(c.is_number() ? c.get<double>() : std::nan(""));
      ate[m].push_back(a.is_number() ? a.get<double>() : std::nan(""));
      if (a.is_number()) ate_max = std::max(ate_max, std::min(a.get<double>() * 1.1, 20.0));
    }
  }
  std::ostringstream s;
  ate_max = std::ceil(ate_max / 2.0) * 2.0;  // ticks at quarters: multiples of 0.5
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='960' height='360' viewBox='0 0 960 360' "
       "font-family='DejaVu Sans,Arial,sans-serif'><rect width='960' height='360' fill='white'/>";
  if (!xs.empty()) {
    const std::string unit = summary.value("unit", "");
    Panel(s, 60, 40, 380, 260, "completion", xs, completion, 1.0, modes, min_completion,
          Tick(min_completion), "amplitude (" + unit + ")");
    Panel(s, 540, 40, 380, 260, "ATE % of path (tracked part)", xs, ate, ate_max, modes,
          max_ate_pct, Tick(max_ate_pct) + " %", "amplitude (" + unit + ")");
  }
  s << "</svg>";
  return s.str();
}

}  // namespace abslam::suite
