// One file over 500 lines: the Markdown and the HTML page render the same sections (summary,
// per-system aggregates, regressions, runs, stress) with the same helpers (labels, aggregate
// lookup, cell text); split apart, those helpers would need a header for these two users only.
#include "tools/suite/report.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <utility>

#include "slam/util/atomic_file.h"
#include "tools/suite/aggregate.h"
#include "tools/suite/job.h"
#include "tools/suite/process.h"
#include "tools/suite/stress.h"

namespace abslam::suite {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string Fmt(double v, int precision = 3) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, v);
  return buf;
}

// A built-in run's track_ms over its median ORB extraction in CPU time, "median / p95" (what
// `abslam run` prints as `x extract ... cpu`); "–" for other systems.
std::string ExtractionRatioCell(const Record& r) {
  const double m = RecordNumber(r, "x_extract", "cpu_median"),
               p = RecordNumber(r, "x_extract", "cpu_p95");
  if (!std::isfinite(m)) return Fmt(m);
  return Fmt(m, 2) + " / " + Fmt(p, 2);
}

// The bounds of the success criterion the report's runs were judged by, as text: a stress
// summary's own (results.json `stress.success`), else the default.
std::pair<std::string, std::string> SuccessBounds(const json& stress) {
  const SuccessCriterion criterion = CriterionOf(stress);
  char c[32], a[32];
  std::snprintf(c, sizeof(c), "%g", criterion.min_completion);
  std::snprintf(a, sizeof(a), "%g", criterion.max_ate_pct);
  return {c, a};
}

// The stress summary's success criterion and breakdown rule, in words ("<" and ">" escaped for
// HTML when `html`).
std::string StressRule(const json& stress, bool html) {
  const auto [cs, as] = SuccessBounds(stress);
  const std::string ge = html ? "&ge;" : ">=", le = html ? "&le;" : "<=";
  return "A run is ok at completion " + ge + " " + cs + " and ATE " + le + " " + as +
         " % of the path. Breakdown = smallest amplitude where the mean completion is below " + cs +
         ", fewer than half of the runs are ok, or the median ATE is above " + as + " %.";
}

std::string Html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The system's label: what it is (SystemSpec::Label), for the built-in modes without a table.
std::string Label(const ReportInfo& info, const std::string& system) {
  const auto it = info.labels.find(system);
  if (it != info.labels.end()) return it->second;
  if (auto builtin = BuiltinSystem(system)) return builtin->Label();
  return system;
}

const Aggregate* FindAggregate(const ReportInfo& info, const std::string& scenario,
                               const std::string& system) {
  for (const auto& a : info.aggregates) {
    if (!a.amplitude && a.scenario == scenario && a.system == system) return &a;
  }
  return nullptr;
}

// A built-in run that regressed, or an aggregate that did.
bool CellRegressed(const std::map<std::string, const Record*>& row, const Aggregate& a,
                   const std::string& system) {
  const auto it = row.find(system);
  return a.Regressed() || (it != row.end() && IsRegression(*it->second));
}

double CellNum(const json& cell, const char* key) {
  return cell.contains(key) && cell[key].is_number() ? cell[key].get<double>() : std::nan("");
}

bool Failed(const Record& r) { return r.value("status", "") == "failed"; }

// Rows (scenario) -> mode -> record, in first-appearance order; stress runs are left out.
struct Table {
  std::vector<std::string> rows;
  std::map<std::string, std::map<std::string, const Record*>> cells;
};

Table SummaryTable(const std::vector<Record>& records) {
  Table t;
  for (const auto& r : records) {
    if (!r.contains("scenario") || r.contains("amplitude")) continue;
    const std::string s = r["scenario"];
    if (!t.cells.count(s)) t.rows.push_back(s);
    t.cells[s][r.value("mode", "")] = &r;
  }
  return t;
}

struct Counts {
  int pass = 0, regression = 0, failed = 0;
};

Counts Count(const std::vector<Record>& records) {
  Counts c;
  for (const auto& r : records) {
    const std::string s = r.value("status", "");
    if (s == "pass") ++c.pass;
    if (s == "regression") ++c.regression;
    if (s == "failed") ++c.failed;
  }
  return c;
}

std::string MachineLine(const json& m) {
  std::ostringstream s;
  s << m.value("host", "?") << ", " << m.value("cpu", "?") << ", " << m.value("cores", 0)
    << " cores, " << m.value("os", "?");
  return s.str();
}

// ---------------------------------------------------------------- markdown
std::string Outcomes(const Aggregate& a) {
  std::string out;
  for (const auto& [name, n] : a.outcomes) {
    out += (out.empty() ? "" : ", ") + name + " " + std::to_string(n);
  }
  return out;
}

std::string Range(const Spread& s, int precision) {
  if (!std::isfinite(s.median)) return "–";
  return Fmt(s.median, precision) + " [" + Fmt(s.min, precision) + ", " + Fmt(s.max, precision) +
         "]";
}

std::string AggregatesMarkdown(const ReportInfo& info) {
  std::ostringstream md;
  md << "## Per system (success: outcome ok or ok_nonzero_exit, completion >= 0.9, ATE <= 3 %; "
        "median [min, max] over the successful runs)\n\n"
        "| input | system | success | outcomes | ATE % | RPE m | completion | scale |\n"
        "|---|---|---:|---|---:|---:|---:|---:|\n";
  for (const auto& a : info.aggregates) {
    if (a.amplitude) continue;
    md << "| `" << a.scenario << "` | " << Label(info, a.system) << " | " << a.successes << "/"
       << a.runs << " | " << Outcomes(a) << " | " << Range(a.ate_pct, 3) << " | " << Range(a.rpe, 4)
       << " | " << Range(a.completion, 3) << " | " << Fmt(a.scale_median, 3) << " |\n";
  }
  md << "\n";
  return md.str();
}

std::string Markdown(const std::vector<Record>& records, const ReportInfo& info) {
  std::ostringstream md;
  const Counts c = Count(records);
  md << "# " << info.title << "\n\n";
  md << "- commit: `" << info.commit << "`";
  if (!info.tree_commit.empty())
    md << " (the binary's; the source tree is at `" << info.tree_commit << "`)";
  md << "\n- machine: " << MachineLine(info.machine) << "\n";
  md << "- wall time: " << Fmt(info.wall_s, 1) << " s\n";
  if (!info.command_line.empty()) md << "- command: `" << info.command_line << "`\n";
  md << "- baseline: " << (info.baseline_path.empty() ? "none" : "`" + info.baseline_path + "`")
     << "\n";
  md << "- runs: " << records.size() << " (" << c.pass << " pass, " << c.regression
     << " regression, " << c.failed << " failed)\n\n";
  for (const auto& p : info.problems) md << "> **bad input skipped:** " << p << "\n\n";
  if (info.kind == "stress" && info.stress.is_object()) {
    md << "## Stress: completion and ATE against amplitude\n\n";
    md << "Amplitude unit: " << info.stress.value("unit", "") << ". "
       << StressRule(info.stress, false) << "\n\n";
    for (const auto& [mode, b] : info.stress["breakdown"].items()) {
      md << "- **" << Label(info, mode) << "** breakdown amplitude: "
         << (b.is_null() ? std::string("none up to the largest tried") : Fmt(b.get<double>(), 3))
         << "\n";
    }
    md << "\n| amplitude |";
    for (const auto& m : info.modes)
      md << " " << m << " completion | " << m << " runs ok | " << m << " ATE % | " << m
         << " RPE m | " << m << " cpu x extract |";
    md << "\n|---|";
    for (size_t i = 0; i < info.modes.size(); ++i) md << "---|---|---|---|---|";
    md << "\n";
    for (const auto& row : info.stress["rows"]) {
      md << "| " << Fmt(row["amplitude"].get<double>(), 2) << " |";
      for (const auto& m : info.modes) {
        const json& cell = row["modes"].contains(m) ? row["modes"][m] : json::object();
        md << " " << Fmt(CellNum(cell, "completion"), 3) << " | " << cell.value("runs_ok", 0) << "/"
           << cell.value("runs", 0) << " | " << Fmt(CellNum(cell, "ate_pct"), 3) << " | "
           << Fmt(CellNum(cell, "rpe"), 4) << " | " << Fmt(CellNum(cell, "cpu_x_extract"), 2)
           << " |";
      }
      md << "\n";
    }
    md << "\n![stress curves](stress.svg)\n\n";
  } else {
    md << "## Summary (median ATE and RPE rmse in metres over the successful runs; (k/N) = "
          "success rate under 1, x = no success)\n\n| scenario |";
    for (const auto& m : info.modes) md << " " << Label(info, m) << " ATE | RPE |";
    md << "\n|---|";
    for (size_t i = 0; i < info.modes.size(); ++i) md << "---:|---:|";
    md << "\n";
    const Table t = SummaryTable(records);
    for (const auto& s : t.rows) {
      md << "| `" << s << "` |";
      for (const auto& m : info.modes) {
        const Aggregate* a = FindAggregate(info, s, m);
        if (!a) {
          md << " | |";
          continue;
        }
        const bool reg = CellRegressed(t.cells.at(s), *a, m);
        const std::string w = reg && a->successes ? "**" : "";
        md << " " << w << a->Cell(a->ate_m.median) << w << (reg ? " ⚠" : "") << " | " << w
           << a->Cell(a->rpe.median) << w << " |";
      }
      md << "\n";
    }
    md << "\n";
    md << AggregatesMarkdown(info);
  }
  md << "## Regressions\n\n";
  int n_reg = 0;
  for (const auto& r : records) {
    if (!IsRegression(r)) continue;
    ++n_reg;
    md << "- ⚠ **" << r.value("job_id", "") << "**:";
    for (const auto& reason : r["regression_reasons"])
      md << " " << reason.get<std::string>() << ";";
    md << " log `" << r.value("log", "") << "`\n";
  }
  for (const auto& a : info.aggregates) {
    if (!a.Regressed()) continue;
    ++n_reg;
    md << "- ⚠ **" << a.scenario << " / " << a.system << "**";
    if (!a.success_reasons.empty()) md << " success rate:";
    for (const auto& reason : a.success_reasons) md << " " << reason << ";";
    if (!a.figure_reasons.empty()) md << " figures:";
    for (const auto& reason : a.figure_reasons) md << " " << reason << ";";
    md << "\n";
  }
  if (n_reg == 0) md << "None.\n";
  md << "\n## Failed runs\n\n";
  int n_failed = 0;
  for (const auto& r : records) {
    if (!Failed(r)) continue;
    ++n_failed;
    md << "- x **" << r.value("job_id", "") << "**: " << r.value("outcome", "failed") << ", "
       << r.value("error", r.value("note", "completion " + Fmt(RecordNumber(r, "completion"))))
       << "; log `" << r.value("log", "") << "`\n";
  }
  if (n_failed == 0) md << "None.\n";
  md << "\n## All runs\n\n| run | status | outcome | completion | ATE m | ATE % | RPE m | RPE deg "
        "| frames | "
        "track ms median | track ms p95 | cpu x extract | fps | wall s "
        "|\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : records) {
    const std::string outcome = r.value("outcome", "");
    md << "| `" << r.value("job_id", "") << "` | " << r.value("status", "") << " | "
       << (outcome == "ok_nonzero_exit" ? "**ok_nonzero_exit** ⚠" : outcome) << " | "
       << Fmt(RecordNumber(r, "completion")) << " | " << Fmt(RecordNumber(r, "ate", "rmse"))
       << " | " << Fmt(RecordNumber(r, "ate_pct")) << " | "
       << Fmt(RecordNumber(r, "rpe_trans", "rmse"), 4) << " | "
       << Fmt(RecordNumber(r, "rpe_rot_deg", "rmse"), 3) << " | "
       << Fmt(RecordNumber(r, "frames"), 0) << " | " << Fmt(RecordNumber(r, "track_ms_median"), 2)
       << " | " << Fmt(RecordNumber(r, "track_ms_p95"), 2) << " | " << ExtractionRatioCell(r)
       << " | " << Fmt(RecordNumber(r, "fps"), 1) << " | " << Fmt(RecordNumber(r, "wall_s"), 1)
       << " |\n";
  }
  md << "\n## Trajectories\n\n";
  for (const auto& r : records) {
    if (!r.contains("plot")) continue;
    md << "### " << r.value("job_id", "") << "\n\n![" << r.value("job_id", "") << "]("
       << r.value("plot", "") << ")\n\n";
  }
  return md.str();
}

// ---------------------------------------------------------------- HTML
const char* kCss =
    R"(body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;margin:24px;color:#222;max-width:1400px}
h1{font-size:24px;margin-bottom:4px}h2{font-size:19px;border-bottom:1px solid #ccc;padding-bottom:3px;margin-top:28px}
table{border-collapse:collapse;font-size:13px;margin:8px 0}th,td{border:1px solid #bbb;padding:4px 8px}
th{background:#eef1f5}td.n{text-align:right;font-variant-numeric:tabular-nums}
td.x{text-align:center;color:#a00;font-weight:bold}tr.reg td,td.reg{background:#ffd8d8;font-weight:bold}
.pass{color:#176b17;font-weight:bold}.failed{color:#a00;font-weight:bold}.regression{color:#c00;font-weight:bold}
.meta{font-size:13px;color:#444;line-height:1.6}.warn{background:#fff3cd;border:1px solid #e0c060;padding:6px 10px;margin:6px 0}
.plots{display:flex;flex-wrap:wrap;gap:12px}.plots figure{margin:0;border:1px solid #ddd;padding:6px}
.plots img{width:600px;max-width:100%;height:auto}figcaption{font-size:12px;text-align:center}code{font-size:12px})";

std::string StatusSpan(const std::string& s) {
  return "<span class=\"" + s + "\">" + s + "</span>";
}

std::string HtmlStress(const ReportInfo& info) {
  std::ostringstream h;
  h << "<h2>Stress: completion and ATE against amplitude</h2><p class=\"meta\">Amplitude unit: "
    << Html(info.stress.value("unit", "")) << ". " << StressRule(info.stress, true) << "</p><ul>";
  for (const auto& [mode, b] : info.stress["breakdown"].items()) {
    h << "<li><b>" << Html(Label(info, mode)) << "</b> breakdown amplitude: "
      << (b.is_null() ? std::string("none up to the largest tried") : Fmt(b.get<double>(), 3))
      << "</li>";
  }
  h << "</ul><table><tr><th rowspan=2>amplitude</th>";
  for (const auto& m : info.modes) h << "<th colspan=5>" << Html(Label(info, m)) << "</th>";
  h << "</tr><tr>";
  for (size_t i = 0; i < info.modes.size(); ++i)
    h << "<th>completion</th><th>runs ok</th><th>ATE %</th><th>RPE m</th><th>cpu x extract</th>";
  h << "</tr>";
  for (const auto& row : info.stress["rows"]) {
    h << "<tr><td class=n>" << Fmt(row["amplitude"].get<double>(), 2) << "</td>";
    for (const auto& m : info.modes) {
      const json& cell = row["modes"].contains(m) ? row["modes"][m] : json::object();
      const bool broken = cell.value("broken", false);
      const std::string cls = broken ? "n reg" : "n";
      h << "<td class=\"" << cls << "\">" << Fmt(CellNum(cell, "completion"), 3)
        << "</td><td class=\"" << cls << "\">" << cell.value("runs_ok", 0) << "/"
        << cell.value("runs", 0) << "</td><td class=\"" << cls << "\">"
        << Fmt(CellNum(cell, "ate_pct"), 3) << "</td><td class=\"" << cls << "\">"
        << Fmt(CellNum(cell, "rpe"), 4) << "</td><td class=\"" << cls << "\">"
        << Fmt(CellNum(cell, "cpu_x_extract"), 2) << "</td>";
    }
    h << "</tr>";
  }
  h << "</table>" << info.stress_plot_svg;
  return h.str();
}

std::string HtmlSummary(const std::vector<Record>& records, const ReportInfo& info) {
  std::ostringstream h;
  const auto [min_completion, max_ate] = SuccessBounds(info.stress);
  h << "<h2>Summary</h2><p class=\"meta\">Median ATE and RPE (translation) rmse in metres over "
       "the successful runs, Sim(3)-aligned. A run succeeds with outcome ok or ok_nonzero_exit, "
       "completion &ge; "
    << min_completion << " and ATE &le; " << max_ate
    << " % of the path. (k/N) = success rate under 1, x = no success. Red = regression against "
       "the baseline. Bold = best.</p>";
  h << "<table><tr><th rowspan=2>scenario</th>";
  for (const auto& m : info.modes) h << "<th colspan=2>" << Html(Label(info, m)) << "</th>";
  h << "</tr><tr>";
  for (size_t i = 0; i < info.modes.size(); ++i) h << "<th>ATE</th><th>RPE</th>";
  h << "</tr>";
  const Table t = SummaryTable(records);
  for (const auto& s : t.rows) {
    const auto& row = t.cells.at(s);
    double best_ate = INFINITY, best_rpe = INFINITY;
    int present = 0;
    for (const auto& m : info.modes) {
      const Aggregate* a = FindAggregate(info, s, m);
      if (!a) continue;
      ++present;
      if (a->successes == 0) continue;
      best_ate = std::min(best_ate, a->ate_m.median);
      best_rpe = std::min(best_rpe, a->rpe.median);
    }
    h << "<tr><td><code>" << Html(s) << "</code></td>";
    for (const auto& m : info.modes) {
      const Aggregate* a = FindAggregate(info, s, m);
      if (!a) {
        h << "<td></td><td></td>";
      } else if (a->successes == 0) {
        h << "<td class=x>x</td><td class=x>x</td>";
      } else {
        const std::string cls = CellRegressed(row, *a, m) ? "n reg" : "n";
        const double ate = a->ate_m.median, rpe = a->rpe.median;
        const bool several = present > 1;
        auto cell = [&](double v, bool best) {
          const std::string text = Html(a->Cell(v));
          return "<td class=\"" + cls + "\">" + (best ? "<b>" + text + "</b>" : text) + "</td>";
        };
        h << cell(ate, several && ate == best_ate) << cell(rpe, several && rpe == best_rpe);
      }
    }
    h << "</tr>";
  }
  h << "</table>";
  h << "<h2>Per system</h2><table><tr><th>input</th><th>system</th><th>success</th>"
       "<th>outcomes</th><th>ATE % median [min, max]</th><th>RPE m</th><th>completion</th>"
       "<th>scale</th></tr>";
  for (const auto& a : info.aggregates) {
    if (a.amplitude) continue;
    h << "<tr" << (a.Regressed() ? " class=reg" : "") << "><td><code>" << Html(a.scenario)
      << "</code></td><td>" << Html(Label(info, a.system)) << "</td><td class=n>" << a.successes
      << "/" << a.runs << "</td><td>" << Html(Outcomes(a)) << "</td><td class=n>"
      << Range(a.ate_pct, 3) << "</td><td class=n>" << Range(a.rpe, 4) << "</td><td class=n>"
      << Range(a.completion, 3) << "</td><td class=n>" << Fmt(a.scale_median, 3) << "</td></tr>";
  }
  h << "</table>";
  return h.str();
}

std::string HtmlRuns(const std::vector<Record>& records, const ReportInfo& info) {
  std::ostringstream h;
  h << "<h2>Regressions</h2>";
  int n = 0;
  for (const auto& r : records) {
    if (!IsRegression(r)) continue;
    ++n;
    h << "<div class=warn>&#9888; <b>" << Html(r.value("job_id", "")) << "</b>: ";
    for (const auto& reason : r["regression_reasons"]) h << Html(reason.get<std::string>()) << "; ";
    h << "log <a href=\"" << Html(r.value("log", "")) << "\">" << Html(r.value("log", ""))
      << "</a></div>";
  }
  for (const auto& a : info.aggregates) {
    if (!a.Regressed()) continue;
    ++n;
    h << "<div class=warn>&#9888; <b>" << Html(a.scenario + " / " + a.system) << "</b>: ";
    if (!a.success_reasons.empty()) h << "success rate: ";
    for (const auto& reason : a.success_reasons) h << Html(reason) << "; ";
    if (!a.figure_reasons.empty()) h << "figures: ";
    for (const auto& reason : a.figure_reasons) h << Html(reason) << "; ";
    h << "</div>";
  }
  if (n == 0) h << "<p>None.</p>";
  h << "<h2>All runs</h2><table><tr><th>run</th><th>status</th><th>outcome</th>"
       "<th>completion</th><th>ATE m</th><th>ATE %</th>"
       "<th>RPE m</th><th>RPE deg</th><th>frames</th><th>track ms median</th><th>track ms "
       "p95</th><th>cpu x extract</th><th>fps</th>"
       "<th>wall s</th><th>note</th></tr>";
  for (const auto& r : records) {
    const std::string status = r.value("status", "");
    h << "<tr" << (IsRegression(r) ? " class=reg" : "") << "><td><code>"
      << Html(r.value("job_id", "")) << "</code></td><td>" << StatusSpan(status) << "</td><td>"
      << Html(r.value("outcome", ""))
      << (r.value("outcome", "") == "ok_nonzero_exit" ? " &#9888;" : "") << "</td>";
    for (const auto& [v, p] :
         std::vector<std::pair<double, int>>{{RecordNumber(r, "completion"), 3},
                                             {RecordNumber(r, "ate", "rmse"), 3},
                                             {RecordNumber(r, "ate_pct"), 3},
                                             {RecordNumber(r, "rpe_trans", "rmse"), 4},
                                             {RecordNumber(r, "rpe_rot_deg", "rmse"), 3},
                                             {RecordNumber(r, "frames"), 0},
                                             {RecordNumber(r, "track_ms_median"), 2},
                                             {RecordNumber(r, "track_ms_p95"), 2}}) {
      h << "<td class=n>" << Fmt(v, p) << "</td>";
    }
    h << "<td class=n>" << ExtractionRatioCell(r) << "</td><td class=n>"
      << Fmt(RecordNumber(r, "fps"), 1) << "</td><td class=n>" << Fmt(RecordNumber(r, "wall_s"), 1)
      << "</td>";
    h << "<td>" << Html(r.value("error", r.value("note", ""))) << " <a href=\""
      << Html(r.value("log", "")) << "\">log</a></td></tr>";
  }
  h << "</table>";
  return h.str();
}

std::string HtmlPlots(const fs::path& dir, const std::vector<Record>& records) {
  std::ostringstream h;
  h << "<h2>Trajectories</h2><div class=plots>";
  int n = 0;
  for (const auto& r : records) {
    if (!r.contains("plot")) continue;
    const std::string b64 = Base64File(dir / r.value("plot", ""));
    if (b64.empty()) continue;
    ++n;
    h << "<figure><img alt=\"" << Html(r.value("job_id", "")) << "\" src=\"data:image/png;base64,"
      << b64 << "\"><figcaption>" << Html(r.value("job_id", "")) << " — "
      << StatusSpan(r.value("status", "")) << "</figcaption></figure>";
  }
  if (n == 0) h << "<p>No trajectory plots.</p>";
  h << "</div>";
  return h.str();
}

std::string HtmlPage(const fs::path& dir, const std::vector<Record>& records,
                     const ReportInfo& info) {
  std::ostringstream h;
  const Counts c = Count(records);
  h << "<!DOCTYPE html><html lang=en><head><meta charset=utf-8><title>" << Html(info.title)
    << "</title><style>" << kCss << "</style></head><body><h1>" << Html(info.title) << "</h1>";
  h << "<div class=meta>commit <code>" << Html(info.commit) << "</code>";
  if (!info.tree_commit.empty())
    h << " (the binary's; the source tree is at <code>" << Html(info.tree_commit) << "</code>)";
  h << "<br>machine " << Html(MachineLine(info.machine)) << "<br>wall time " << Fmt(info.wall_s, 1)
    << " s";
  if (!info.command_line.empty()) h << "<br>command <code>" << Html(info.command_line) << "</code>";
  h << "<br>baseline "
    << (info.baseline_path.empty() ? "none" : "<code>" + Html(info.baseline_path) + "</code>");
  h << "<br>runs " << records.size() << ": " << StatusSpan("pass") << " " << c.pass << ", "
    << StatusSpan("regression") << " " << c.regression << ", " << StatusSpan("failed") << " "
    << c.failed << "</div>";
  for (const auto& p : info.problems)
    h << "<div class=warn>bad input skipped: " << Html(p) << "</div>";
  if (info.kind == "stress" && info.stress.is_object()) {
    h << HtmlStress(info);
  } else {
    h << HtmlSummary(records, info);
  }
  h << HtmlRuns(records, info) << HtmlPlots(dir, records) << "</body></html>\n";
  return h.str();
}

}  // namespace

void WriteReport(const fs::path& dir, const std::vector<Record>& records, const ReportInfo& info) {
  fs::create_directories(dir);
  json root;
  root["results"] = records;
  root["kind"] = info.kind;
  root["commit"] = info.commit;
  if (!info.tree_commit.empty()) root["tree_commit"] = info.tree_commit;
  root["machine"] = info.machine;
  root["wall_s"] = info.wall_s;
  root["modes"] = info.modes;
  json systems = json::array();
  for (const auto& m : info.modes) systems.push_back({{"name", m}, {"label", Label(info, m)}});
  root["systems"] = systems;
  json aggregates = json::array();
  for (const auto& a : info.aggregates) aggregates.push_back(AggregateJson(a));
  root["aggregates"] = aggregates;
  if (!info.command_line.empty()) root["command"] = info.command_line;
  if (!info.baseline_path.empty()) root["baseline"] = info.baseline_path;
  json regressions = json::array();
  for (const auto& r : records) {
    if (IsRegression(r)) regressions.push_back(r.value("job_id", ""));
  }
  for (const auto& a : info.aggregates) {
    if (a.Regressed()) regressions.push_back(a.scenario + "/" + a.system);
  }
  root["regressions"] = regressions;
  if (!info.problems.empty()) root["bad_inputs"] = info.problems;
  if (info.stress.is_object()) root["stress"] = info.stress;
  WriteFileAtomic(dir / "results.json", root.dump(2) + "\n");
  if (!info.stress_plot_svg.empty())
    WriteFileAtomic(dir / "stress.svg", info.stress_plot_svg + "\n");
  WriteFileAtomic(dir / "report.md", Markdown(records, info));
  WriteFileAtomic(dir / "index.html", HtmlPage(dir, records, info));
}

}  // namespace abslam::suite
