#include "tools/suite/runner.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "slam/feature/orb_extractor.h"
#include "slam/io/sequence.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tools/suite/process.h"
#include "tools/suite/progress.h"
#include "tools/suite/record.h"
#include "tools/suite/system_run.h"

namespace abslam::suite {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// Sequence task shared by the modes of one input (and amplitude/seed).
struct SeqTask {
  enum class State { kPending, kRunning, kReady, kFailed };
  const Job* job = nullptr;  // first job that needs it (defines the command)
  std::string key;
  State state = State::kPending;
  std::string error;
  double wall_s = 0.0;
  bool generated_now = false;
};

fs::path SequenceDir(const RunnerOptions& o, const std::string& key) { return o.cache_dir / key; }

// Inter-process lock on the cache entry (shards on one machine share a cache).
class FileLock {
 public:
  explicit FileLock(const fs::path& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~FileLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

// Generates (or shakes) the job's sequence into the cache unless it is there already.
void EnsureSequence(const RunnerOptions& o, SeqTask* task) {
  const Job& job = *task->job;
  const fs::path dir = SequenceDir(o, task->key);
  FileLock lock(o.cache_dir / (task->key + ".lock"));
  if (fs::is_directory(dir)) return;
  const fs::path tmp = o.cache_dir / (task->key + ".tmp-" + std::to_string(::getpid()));
  const fs::path log = o.cache_dir / (task->key + ".log");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::remove(log, ec);
  std::vector<std::string> argv = {o.abslam_exe};
  if (job.input.is_sequence) {
    argv.insert(argv.end(),
                {"shake", job.input.path.string(), "-o", tmp.string(), "--amp-deg",
                 Num(job.amplitude.value_or(0.0)), "--seed", std::to_string(job.seed.value_or(0)),
                 "--exposure-ms", Num(job.exposure_ms)});
  } else {
    argv.insert(argv.end(), {"generate", job.input.path.string(), "-o", tmp.string(), "--quiet"});
    if (job.duration_s) argv.insert(argv.end(), {"--duration", Num(*job.duration_s)});
    if (job.amplitude) argv.insert(argv.end(), {"--shake", Num(*job.amplitude)});
    if (job.seed) argv.insert(argv.end(), {"--seed", std::to_string(*job.seed)});
  }
  const ProcessResult r = RunProcess(argv, log, o.job_timeout_s);
  task->wall_s = r.wall_s;
  task->generated_now = true;
  if (!r.Ok() || !fs::is_directory(tmp)) {
    fs::remove_all(tmp, ec);
    task->state = SeqTask::State::kFailed;
    task->error = std::string(job.input.is_sequence ? "shake" : "generate") + " " +
                  (r.Ok() ? "wrote no folder" : r.Describe());
    return;
  }
  fs::rename(tmp, dir, ec);
  if (ec && !fs::is_directory(dir)) {
    task->state = SeqTask::State::kFailed;
    task->error = "cannot move the sequence into the cache: " + ec.message();
  }
  fs::remove_all(tmp, ec);
}

void AppendFile(const fs::path& from, const fs::path& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) return;
  std::ofstream out(to, std::ios::app | std::ios::binary);
  out << in.rdbuf();
}

Record BaseRecord(const Job& job) {
  Record r;
  r["scenario"] = job.input.name;
  r["mode"] = job.mode;
  r["system"] = job.mode;
  r["repeat"] = job.repeat;
  if (job.amplitude) r["amplitude"] = *job.amplitude;
  if (job.seed) r["seed"] = *job.seed;
  if (job.duration_s) r["duration_s"] = *job.duration_s;
  r["job_id"] = job.Id();
  r["job_index"] = job.index;
  r["cache_key"] = job.CacheKey();
  r["input"] = job.input.path.string();
  return r;
}

// Settings for a run on a shaken copy of a recorded sequence: the original's nFeatures. `shake`
// crops a margin that grows with the amplitude, and a crop can move the image below the 1200 px
// width at which the default doubles (KITTI: 1226 px, 1194 at 2 degrees, 1164 at 4), so the curve
// would compare different extractors across amplitudes instead of one SLAM under more shake.
// Nothing when the original cannot be opened (run then uses its own defaults).
std::vector<std::pair<std::string, std::string>> ShakenRunSettings(const Job& job) {
  int width = 0;
  try {
    width = OpenSequence(job.input.path).camera.width;
  } catch (const std::exception& e) {
    spdlog::warn("{}: {}; the shaken copy runs with default settings", job.Id(), e.what());
    return {};
  }
  return {{"ORBextractor.nFeatures", std::to_string(DefaultFeatureCount(width))}};
}

// A variant's overlay as a digest: --resume keeps a variant's result only for the same settings.
// Empty for every other system.
std::string VariantDigest(const Job& job) {
  if (!job.system || !job.system->IsVariant()) return "";
  return ContentHash(RunSettingsText(*job.system, {}));
}

// The settings file of a built-in run in `dir`: the shaken copy's nFeatures, the RANSAC seed of
// a variant's repeat, and a variant's overlay (which wins; it cannot set the seed when it
// repeats). Empty path when there is nothing to set.
fs::path RunSettings(const Job& job, const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> first;
  if (job.input.is_sequence) first = ShakenRunSettings(job);
  if (job.system && job.system->Runs() > 1) {
    first.emplace_back(kDrawnSetting, std::to_string(job.repeat));
  }
  const std::string text =
      job.system ? RunSettingsText(*job.system, first) : RunSettingsText(SystemSpec{}, first);
  if (text.empty()) return {};
  const fs::path path = dir / "settings.yaml";
  WriteFileAtomic(path, text);
  return path;
}

// `abslam eval` of dir/traj.txt against the sequence's ground truth; its JSON goes into the
// record. A missing trajectory, or one eval cannot pair, is completion 0 with a note. True when
// eval gave figures.
bool EvaluateInto(const fs::path& dir, const fs::path& seq_dir, const RunnerOptions& o,
                  double time_left_s, Record* record) {
  Record& r = *record;
  const fs::path log = dir / "log.txt";
  const bool has_traj =
      fs::is_regular_file(dir / "traj.txt") && fs::file_size(dir / "traj.txt") > 0;
  std::vector<std::string> eval = {o.abslam_exe,
                                   "eval",
                                   (seq_dir / "groundtruth.txt").string(),
                                   (dir / "traj.txt").string(),
                                   "--json",
                                   (dir / "eval.json").string()};
  if (o.plots) eval.insert(eval.end(), {"--plot", (dir / "traj.png").string()});
  const ProcessResult ev =
      has_traj ? RunProcess(eval, log, time_left_s > 1 ? time_left_s : 1) : ProcessResult{};
  if (has_traj && ev.Ok() && fs::is_regular_file(dir / "eval.json")) {
    try {
      const json e = json::parse(ReadFileToString(dir / "eval.json"));
      for (const auto& [k, v] : e.items()) {
        if (!r.contains(k)) r[k] = v;
      }
    } catch (const std::exception& ex) {
      r["error"] = std::string("eval JSON unreadable: ") + ex.what();
    }
  } else if (!has_traj || (ev.exited && ev.exit_code != 0)) {
    // Nothing tracked (or nothing eval could pair): a failed run, not a crash.
    r["completion"] = 0.0;
    r["note"] = has_traj ? "eval " + ev.Describe() + " (see log)" : "no trajectory";
  } else {
    r["error"] = "eval " + ev.Describe();
  }
  return r.contains("ate_pct") && !r.contains("error");
}

// Outcome of a built-in run from its record.
std::string BuiltinOutcome(const Record& r) {
  if (r.contains("error")) return "crash";
  const double c =
      r.contains("completion") && r["completion"].is_number() ? r["completion"].get<double>() : 0.0;
  return c < 0.1 ? (r.value("note", "") == "no trajectory" ? "no_output" : "too_few_poses") : "ok";
}

// run + eval for one job; the sequence is ready.
Record ExecuteJob(const Job& job, const SeqTask& seq, const RunnerOptions& o) {
  const fs::path rel = JobDir(job);
  const fs::path dir = o.report_dir / rel;
  fs::create_directories(dir);
  for (const char* f : {"log.txt", "traj.txt", "stats.csv", "stats.timing.csv", "settings.yaml",
                        "eval.json", "traj.png", "run.json"}) {
    std::error_code ec;
    fs::remove(dir / f, ec);
  }
  const fs::path log = dir / "log.txt";
  Record r = BaseRecord(job);
  r["log"] = (rel / "log.txt").string();
  const fs::path seq_dir = SequenceDir(o, seq.key);
  r["sequence"] = seq_dir.string();
  if (seq.generated_now) r["generate_wall_s"] = seq.wall_s;
  AppendFile(o.cache_dir / (seq.key + ".log"), log);
  if (seq.state == SeqTask::State::kFailed) {
    r["error"] = seq.error;
    r["outcome"] = "crash";
    r["wall_s"] = 0.0;
    return r;
  }
  const auto start = std::chrono::steady_clock::now();
  if (job.system && !job.system->IsBuiltin()) {
    ExecuteSystemJob(job, seq_dir, dir, o, &r, [&](double time_left_s) {
      return EvaluateInto(dir, seq_dir, o, time_left_s, &r);
    });
    if (fs::is_regular_file(dir / "traj.png")) r["plot"] = (rel / "traj.png").string();
    r["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  std::vector<std::string> run_argv = {o.abslam_exe,
                                       "run",
                                       seq_dir.string(),
                                       "--mode",
                                       job.system ? job.system->builtin_mode : job.mode,
                                       "--deterministic",
                                       "--quiet",
                                       "-o",
                                       (dir / "traj.txt").string(),
                                       "--stats",
                                       (dir / "stats.csv").string()};
  const fs::path settings = RunSettings(job, dir);
  if (!settings.empty()) run_argv.insert(run_argv.end(), {"--settings", settings.string()});
  if (job.system && job.system->IsVariant()) {
    r["builtin"] = job.system->builtin_mode;
    r["label"] = job.system->Label();
    r["settings_digest"] = VariantDigest(job);
    if (!settings.empty()) r["settings"] = (rel / "settings.yaml").string();
  }
  const ProcessResult run = RunProcess(run_argv, log, o.job_timeout_s);
  r["run_wall_s"] = run.wall_s;
  if (!run.Ok()) {
    r["error"] = "run " + run.Describe();
  } else {
    if (auto stats = ReadStatsCsv(dir / "stats.csv")) {
      r["frames"] = stats->frames;
      r["track_ms_median"] = stats->track_ms_median;
      r["track_ms_p95"] = stats->track_ms_p95;
      if (const auto& x = stats->x_extract) {
        r["x_extract"] = {{"median", x->median},
                          {"p95", x->p95},
                          {"cpu_median", x->cpu_median},
                          {"cpu_p95", x->cpu_p95}};
      }
      r["fps"] = run.wall_s > 0 ? stats->frames / run.wall_s : 0.0;
    } else {
      r["error"] = "run wrote no readable STATS.csv";
    }
    EvaluateInto(dir, seq_dir, o, o.job_timeout_s - run.wall_s, &r);
    if (fs::is_regular_file(dir / "traj.png")) r["plot"] = (rel / "traj.png").string();
  }
  r["outcome"] = BuiltinOutcome(r);
  r["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::optional<Record> LoadPrevious(const Job& job, const RunnerOptions& o) {
  const fs::path path = o.report_dir / JobDir(job) / "result.json";
  if (!fs::is_regular_file(path)) return std::nullopt;
  try {
    // The typed reading refuses a mistyped record (then the job runs again).
    Record r = SuiteRecord::FromJson(json::parse(ReadFileToString(path)), path.string()).ToJson();
    if (r.value("cache_key", "") != job.CacheKey() || r.value("mode", "") != job.mode ||
        r.value("repeat", 0) != job.repeat || r.value("settings_digest", "") != VariantDigest(job))
      return std::nullopt;
    if (r.contains("error")) return std::nullopt;  // crashes and timeouts are retried
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The finished job's line: "[3/8] bumpy-day__ab: completion 1.000, ATE 0.150 % (12.0 s)".
std::string DoneLine(const Record& r, int done, int total) {
  std::string what = r.value("error", "");
  if (what.empty()) {
    char buf[160];
    auto num = [&](const char* k) {
      return r.contains(k) && r[k].is_number() ? r[k].get<double>() : std::nan("");
    };
    std::snprintf(buf, sizeof(buf), "completion %.3f, ATE %.3f %%", num("completion"),
                  num("ate_pct"));
    what = buf;
    const std::string outcome = r.value("outcome", "");
    if (!outcome.empty() && outcome != "ok") what += ", " + outcome;
  }
  char wall[32];
  std::snprintf(wall, sizeof(wall), "%.1f", r.value("wall_s", 0.0));
  return "[" + std::to_string(done) + "/" + std::to_string(total) + "] " +
         r.value("job_id", std::string()) + ": " + what + " (" + wall + " s)";
}

}  // namespace

void RunnerOptions::Check() const {
  Require(parallel >= 1, "-j: expected at least 1 job at once");
  Require(job_timeout_s > 0, "--timeout: expected a positive number of seconds");
  Require(!abslam_exe.empty(), "--abslam: empty program path");
}

fs::path JobDir(const Job& job) { return fs::path("jobs") / job.Id(); }

std::vector<Record> RunJobs(const std::vector<Job>& jobs, const RunnerOptions& o) {
  o.Check();
  KillChildrenOnTermination();
  fs::create_directories(o.report_dir / "jobs");
  fs::create_directories(o.cache_dir);
  std::vector<std::optional<Record>> records(jobs.size());
  std::map<std::string, SeqTask> seqs;
  std::vector<size_t> todo;
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (o.resume) records[i] = LoadPrevious(jobs[i], o);
    if (records[i]) {
      spdlog::info("resume: keeping {}", jobs[i].Id());
      continue;
    }
    todo.push_back(i);
    const std::string key = jobs[i].CacheKey();
    auto [it, fresh] = seqs.emplace(key, SeqTask{});
    if (fresh) {
      it->second.job = &jobs[i];
      it->second.key = key;
    }
  }
  std::mutex mu;
  std::condition_variable cv;
  std::vector<bool> started(jobs.size(), false);
  const int total = static_cast<int>(todo.size());
  int done = 0;
  ProgressOptions progress_options;
  progress_options.style = o.progress;
  Progress progress(total, progress_options,
                    o.progress == ProgressStyle::kLines
                        ? std::function<void(const std::string&)>([](const std::string& text) {
                            spdlog::info("{}", text.substr(0, text.find_last_not_of('\n') + 1));
                          })
                        : nullptr);
  // Log lines of the workers scroll above the terminal status line instead of running into it.
  const ProgressLogging logging(&progress);
  auto worker = [&] {
    std::unique_lock<std::mutex> lock(mu);
    for (;;) {
      // Prefer a job whose sequence is ready; else start a pending sequence; else wait.
      size_t job_pick = jobs.size();
      SeqTask* seq_pick = nullptr;
      bool any_left = false;
      for (size_t i : todo) {
        if (started[i]) continue;
        any_left = true;
        const SeqTask& s = seqs.at(jobs[i].CacheKey());
        if (s.state == SeqTask::State::kReady || s.state == SeqTask::State::kFailed) {
          job_pick = i;
          break;
        }
      }
      if (job_pick == jobs.size()) {
        for (auto& [key, s] : seqs) {
          if (s.state == SeqTask::State::kPending) {
            seq_pick = &s;
            break;
          }
        }
      }
      if (job_pick == jobs.size() && !seq_pick) {
        if (!any_left) return;
        cv.wait(lock);
        continue;
      }
      if (seq_pick) {
        seq_pick->state = SeqTask::State::kRunning;
        lock.unlock();
        const std::string seq_item = "generate " + seq_pick->job->SequenceId();
        progress.Start(seq_item);
        try {
          EnsureSequence(o, seq_pick);
        } catch (const std::exception& e) {
          seq_pick->state = SeqTask::State::kFailed;
          seq_pick->error = std::string("sequence: ") + e.what();
        }
        progress.Finish(seq_item);
        lock.lock();
        if (seq_pick->state == SeqTask::State::kRunning) seq_pick->state = SeqTask::State::kReady;
      } else {
        started[job_pick] = true;
        const SeqTask seq = seqs.at(jobs[job_pick].CacheKey());
        lock.unlock();
        progress.Start(jobs[job_pick].Id());
        Record r;
        try {
          r = ExecuteJob(jobs[job_pick], seq, o);
        } catch (const std::exception& e) {
          r = BaseRecord(jobs[job_pick]);
          r["error"] = std::string("suite: ") + e.what();
        }
        AssignStatus(nullptr, &r);
        try {
          WriteFileAtomic(o.report_dir / JobDir(jobs[job_pick]) / "result.json", r.dump(2) + "\n");
        } catch (const std::exception& e) {
          spdlog::error("{}", e.what());
        }
        lock.lock();
        ++done;
        progress.Done(jobs[job_pick].Id(), DoneLine(r, done, total));
        records[job_pick] = std::move(r);
      }
      cv.notify_all();
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min<int>(o.parallel, std::max<int>(1, total));
  for (int t = 0; t < n; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  std::vector<Record> out;
  for (auto& r : records) out.push_back(r ? *r : Record{});
  return out;
}

}  // namespace abslam::suite
