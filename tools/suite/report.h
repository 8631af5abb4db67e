// Report writers for suite, stress and merge: REPORT/results.json (docs/systems.md,
// docs/formats.md), REPORT/report.md and a self-contained REPORT/index.html (inline CSS, images
// embedded as base64, no network). Figures: ATE/RPE in metres, ATE % of path length, times in ms
// and s.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/suite/aggregate.h"
#include "tools/suite/results.h"

namespace abslam::suite {

struct StressCurve;  // stress.h

struct ReportInfo {
  std::string kind = "suite";  // "suite" | "stress"
  std::string title = "abslam suite";
  std::vector<std::string> modes = {"orb", "ab"};  // system names, in column order
  std::map<std::string, std::string> labels;       // system name -> what it is (Label())
  std::vector<Aggregate> aggregates;               // per input x system
  double wall_s = 0.0;
  std::string commit;       // the commit the binary is built from (BuildCommit()), or "unknown"
  std::string tree_commit;  // the source tree's commit where it differs from `commit`, else empty
  nlohmann::json machine;   // MachineInfo()
  std::string command_line;
  std::vector<std::string> problems;  // inputs that failed validation (skipped with --keep-going)
  std::string baseline_path;          // empty = none compared
  nlohmann::json stress;              // stress summary (stress.h StressSummaryJson), or null
  std::string stress_plot_svg;        // inline SVG of the stress curves
};

// Host name, CPU model, cores, OS, compiler and abslam version.
nlohmann::json MachineInfo();

// The source tree this binary was built from, as it is now: `git rev-parse HEAD` there (with
// "-dirty" when tracked files have changes), or "unknown". Not the working directory's
// repository, which may be any project of the user's.
std::string SourceTreeCommit();

// The commit this binary is built from, recorded at build time the same way (BuildCommit.cmake).
std::string BuildCommit();

// Sets info->commit to the binary's commit and info->tree_commit to the source tree's where the
// tree is known and at another commit: the figures come from the binary, and a tree that has
// moved on since the build would otherwise be named for them.
void SetCommits(ReportInfo* info, const std::string& build_commit, const std::string& tree_commit);

// Writes results.json, report.md and index.html into `dir`, each atomically. Per-job files
// referenced by records (plot, log) are relative to `dir`.
void WriteReport(const std::filesystem::path& dir, const std::vector<Record>& records,
                 const ReportInfo& info);

// Base64 of a file's bytes (for inline images); empty when unreadable.
std::string Base64File(const std::filesystem::path& path);

}  // namespace abslam::suite
