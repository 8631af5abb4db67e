#include "tools/suite/system_run.h"

#include <fstream>
#include <map>
#include <mutex>

#include "sim/writer/sha256.h"
#include "slam/eval/trajectory.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tools/suite/process.h"
#include "tools/suite/system_inputs.h"
#include "tools/suite/system_output.h"

namespace abslam::suite {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// sha256 of a program file, computed once per path.
std::string ProgramSha256(const fs::path& program) {
  static std::mutex mu;
  static std::map<std::string, std::string> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(program.string());
  if (it != cache.end()) return it->second;
  std::ifstream in(program, std::ios::binary);
  std::string hex;
  if (in) {
    sim::Sha256 sha;
    std::vector<char> buf(1 << 20);
    while (in) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      if (in.gcount() > 0) sha.Update(buf.data(), static_cast<size_t>(in.gcount()));
    }
    hex = sha.HexDigest();
  }
  cache[program.string()] = hex;
  return hex;
}

std::pair<double, double> GroundTruthRange(const fs::path& seq_dir) {
  const eval::Trajectory gt = eval::ReadTumTrajectory(seq_dir / "groundtruth.txt");
  if (gt.empty()) throw InputError((seq_dir / "groundtruth.txt").string() + ": no poses");
  return {gt.timestamps_s.front(), gt.timestamps_s.back()};
}

}  // namespace

// One run of an external system: a fresh working folder, the process, its output normalised to
// traj.txt, then eval. The run's own facts go to run.json; the outcome to the record.
void ExecuteSystemJob(const Job& job, const fs::path& seq_dir, const fs::path& dir,
                      const RunnerOptions& o, Record* record,
                      const std::function<bool(double)>& evaluate) {
  Record& r = *record;
  const SystemSpec& sys = *job.system;
  const fs::path work = dir / "work";
  std::error_code ec;
  fs::remove_all(work, ec);
  fs::create_directories(work);
  r["out_dir"] = (JobDir(job) / "work").string();
  r["label"] = sys.Label();
  r["poses"] = sys.output.poses;
  const SequenceView view = ReadSequenceView(seq_dir);
  const PlaceholderValues values = PrepareRunInputs(sys, view, work, job.RunSeed(), job.repeat);
  const std::vector<std::string> argv = ExpandArgv(sys, values);
  SpawnOptions spawn;
  spawn.cwd = work;
  for (const auto& [k, v] : ExpandEnv(sys, values)) spawn.env.emplace_back(k, v);
  spawn.log_path = dir / "log.txt";
  spawn.timeout_s = sys.timeout_s;
  const SpawnResult run = SpawnSystem(argv, spawn);
  r["run_wall_s"] = run.wall_s;
  r["frames"] = static_cast<int>(view.timestamps_ns.size());
  const fs::path found = FindOutput(work, sys.output.path);
  json run_json = {{"system", sys.name},
                   {"system_file", sys.file.string()},
                   {"argv", argv},
                   {"cwd", work.string()},
                   {"env", json::object()},
                   {"started", run.started},
                   {"exit_code", run.exited ? json(run.exit_code) : json(nullptr)},
                   {"signal", run.term_signal ? json(run.term_signal) : json(nullptr)},
                   {"timed_out", run.timed_out},
                   {"wall_s", run.wall_s},
                   {"peak_rss_kb", run.peak_rss_kb},
                   {"log_bytes", run.log_bytes},
                   {"log_dropped_bytes", run.log_dropped},
                   {"output", found.empty() ? json(nullptr) : json(found.string())},
                   {"binary", argv[0]},
                   {"binary_sha256", ProgramSha256(argv[0])}};
  for (const auto& [k, v] : spawn.env) run_json["env"][k] = v;
  if (!run.spawn_error.empty()) run_json["spawn_error"] = run.spawn_error;
  const bool clean_exit = run.started && run.exited && run.exit_code == 0;
  std::string outcome, note;
  if (run.timed_out) {
    outcome = "timeout";
    note = "timed out after " + std::to_string(static_cast<int>(sys.timeout_s)) +
           " s (process group killed)";
  } else if (!run.started) {
    outcome = "crash";
    note = "could not start: " + run.spawn_error;
  } else if (found.empty()) {
    outcome = clean_exit ? "no_output" : "crash";
    note = "no file matches output.path '" + sys.output.path + "'" +
           (clean_exit ? "" : "; " + run.Describe());
  } else {
    try {
      const NormalizedTrajectory t =
          ReadSystemOutput(found, sys.output, view.TimesSeconds(), GroundTruthRange(seq_dir));
      run_json["time_unit"] = t.time_unit;
      run_json["poses_read"] = t.timestamps_s.size();
      WriteFileAtomic(dir / "traj.txt", NormalizedTumText(t));
      r["time_unit"] = t.time_unit;
    } catch (const BadOutput& e) {
      outcome = clean_exit ? "no_output" : "crash";
      note = e.what();
    }
    if (outcome.empty()) {
      const bool evaluated = evaluate(o.job_timeout_s);
      const double completion = r.value("completion", 0.0);
      if (!evaluated || completion < sys.min_completion) {
        outcome = "too_few_poses";
        char buf[120];
        std::snprintf(buf, sizeof(buf), "completion %.3f < min_completion %.3f", completion,
                      sys.min_completion);
        note = evaluated ? std::string(buf) : r.value("note", std::string("eval found no pairs"));
      } else {
        outcome = clean_exit ? "ok" : "ok_nonzero_exit";
        if (!clean_exit) note = "valid trajectory, then " + run.Describe();
      }
    }
  }
  r.erase("error");  // a system's misbehaviour is its outcome, not a harness failure
  r["outcome"] = outcome;
  if (!note.empty()) r["note"] = note;
  run_json["outcome"] = outcome;
  WriteFileAtomic(dir / "run.json", run_json.dump(2) + "\n");
  r["run_json"] = (JobDir(job) / "run.json").string();
}

}  // namespace abslam::suite
