// Reading run's STATS.csv in the tools tests: timestamp (s) and state of every row.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace abslam::testing_cli {

struct StatsRow {
  double timestamp_s = 0.0;
  std::string state;
  std::string line;  // the whole row
};

// Rows of a STATS.csv (header skipped). Empty when the file is missing.
inline std::vector<StatsRow> ReadStats(const std::string& path) {
  std::vector<StatsRow> rows;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return rows;  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream s(line);
    StatsRow r;
    std::string ts;
    std::getline(s, ts, ',');
    std::getline(s, r.state, ',');
    r.timestamp_s = std::stod(ts);
    r.line = line;
    rows.push_back(r);
  }
  return rows;
}

inline bool Tracked(const std::string& state) { return state == "ok" || state == "relocalized"; }

}  // namespace abslam::testing_cli
