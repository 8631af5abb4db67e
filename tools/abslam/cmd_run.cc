// abslam run: monocular SLAM over a sequence folder (docs/formats.md): writes TRAJ.txt (TUM,
// frames of the map with the most keyframes) and optionally STATS.csv, prints a summary.
// --print-settings prints the resolved settings (docs/settings.md) instead of running.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "slam/io/sequence.h"
#include "slam/io/settings.h"
#include "slam/io/trajectory_io.h"
#include "slam/system/settings_keys.h"
#include "slam/system/system.h"
#include "slam/util/error.h"
#include "tools/abslam/command.h"
#include "tools/suite/progress.h"

namespace abslam::cli {

void CheckRunSettingsText(const std::string& text) {
  // The settings reader takes a file: the text goes to a private temporary one, and a message
  // names its keys, not that file.
  std::string path = (std::filesystem::temp_directory_path() / "abslam-settings-XXXXXX.yaml");
  const int fd = ::mkstemps(path.data(), 5);
  Require(fd >= 0, "cannot make a temporary settings file in " +
                       std::filesystem::temp_directory_path().string());
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  struct Remove {
    std::string path;
    ~Remove() { std::remove(path.c_str()); }
  } remove{path};
  Require(written, "cannot write a temporary settings file " + path);
  try {
    const Settings settings = LoadSettings(path);
    SystemOptions options;
    settings.ApplyTo(&options.tracking.extractor);
    ApplyProjectKeys(settings, &options);
  } catch (const InputError& e) {
    std::string message = e.what();
    for (size_t at; (at = message.find(path)) != std::string::npos;) message.erase(at, path.size());
    while (!message.empty() && (message[0] == ':' || message[0] == ' ')) message.erase(0, 1);
    throw InputError(message);
  }
}

namespace {

struct RunArgs {
  std::string seq_dir;
  std::string mode = "ab";
  std::string traj = "TRAJ.txt";
  std::string stats;
  std::string settings;
  std::string summary;
  bool deterministic = false;
  bool realtime = false;
  bool quiet = false;
  bool print_settings = false;
  bool settings_doc = false;
};

int RunMain(const RunArgs& a) {
  if (a.settings_doc) {
    std::fputs(SettingsMarkdown().c_str(), stdout);
    return 0;
  }
  Require(!a.seq_dir.empty(), "SEQ_DIR is required");
  if (a.quiet) spdlog::set_level(spdlog::level::warn);
  if (a.print_settings) {
    Sequence seq = OpenSequence(a.seq_dir);
    std::optional<Settings> settings;
    if (!a.settings.empty()) {
      settings = LoadSettings(a.settings);
      settings->ApplyTo(&seq);
    }
    const SystemOptions options =
        MakeSystemOptions(seq, settings ? &*settings : nullptr, a.mode == "ab");
    std::fputs(ResolvedSettingsText(options, settings ? &*settings : nullptr).c_str(), stdout);
    return 0;
  }
  // Outputs are checked before the run and written together afterwards: a run never leaves one
  // of them behind when the other cannot be written.
  CheckWritable(a.traj, "-o");
  if (!a.stats.empty()) {
    Require(std::filesystem::absolute(a.stats).lexically_normal() !=
                std::filesystem::absolute(a.traj).lexically_normal(),
            "--stats " + a.stats + ": the same file as -o");
    CheckWritable(a.stats, "--stats");
    if (a.deterministic) CheckWritable(TimingSidecarPath(a.stats), "--stats (timing sidecar)");
  }
  if (!a.summary.empty()) {
    for (const std::string& other : {a.traj, a.stats}) {
      Require(other.empty() || std::filesystem::absolute(a.summary).lexically_normal() !=
                                   std::filesystem::absolute(other).lexically_normal(),
              "--summary " + a.summary + ": the same file as another output");
    }
    CheckWritable(a.summary, "--summary");
  }
  Sequence seq = OpenSequence(a.seq_dir);
  std::optional<Settings> settings;
  if (!a.settings.empty()) {
    settings = LoadSettings(a.settings);
    settings->ApplyTo(&seq);
  }
  SystemOptions options = MakeSystemOptions(seq, settings ? &*settings : nullptr, a.mode == "ab");
  options.deterministic = a.deterministic;
  options.realtime = a.realtime;
  std::vector<StampedPose> trajectory;
  std::vector<FrameStats> stats;
  RunSummary s;
  {
    // On a terminal a status line counts the frames; in a log it stays silent until the summary.
    const ProgressStyle style = DetectProgressStyle(stderr, a.quiet);
    std::optional<Progress> progress;
    if (style == ProgressStyle::kTerminal) {
      ProgressOptions popt;
      popt.style = style;
      popt.unit = "frames";
      progress.emplace(static_cast<int>(seq.frames.size()), popt);
    }
    // The SLAM's log lines scroll above the status line instead of running into it.
    const ProgressLogging logging(progress ? &*progress : nullptr);
    s = RunSequence(seq, options, &trajectory, &stats, [&progress](int done, int /*total*/) {
      if (progress) progress->SetDone(done);
    });
  }
  std::vector<std::pair<std::filesystem::path, std::string>> outputs = {
      {a.traj, TumTrajectoryText(trajectory)}};
  // --deterministic promises byte-identical outputs, so the wall-clock column moves to a sidecar.
  if (!a.stats.empty()) {
    outputs.emplace_back(a.stats, StatsCsvText(stats, !a.deterministic));
    if (a.deterministic) outputs.emplace_back(TimingSidecarPath(a.stats), TimingCsvText(stats));
  }
  if (!a.summary.empty()) outputs.emplace_back(a.summary, RunSummaryJson(s));
  WriteFilesAtomic(outputs);
  std::printf("frames        %d\n", s.frames);
  if (!seq.skipped.empty()) {
    std::string where;
    for (const SkippedRow& r : seq.skipped) {
      where += " " + r.index.filename().string() + ":" + std::to_string(r.line);
    }
    std::printf("skipped       %zu index row(s) out of order (not run):%s\n", seq.skipped.size(),
                where.c_str());
  }
  std::printf("tracked       %.1f %%\n", s.frames ? 100.0 * s.tracked / s.frames : 0.0);
  std::printf("trajectory    %zu poses (map with the most keyframes; %d maps)\n", trajectory.size(),
              s.maps);
  std::printf("keyframes     %d\n", s.keyframes);
  std::printf("map points    %d\n", s.map_points);
  std::printf("loops         %zu  merges %zu  relocalisations %d\n", s.loops.size(),
              s.merges.size(), s.relocalisations);
  if (options.loop.enable) {
    std::printf(
        "loop stage    median ms: place query %.2f  insert %.2f  essential graph %.1f  "
        "global BA %.1f\n",
        s.place_query_ms, s.place_insert_ms, s.essential_ms, s.global_ba_ms);
  }
  std::printf("track_ms      median %.2f  p95 %.2f\n", s.track_ms_median, s.track_ms_p95);
  std::printf("              (cpu median %.2f  p95 %.2f; ORB extraction median %.2f, cpu %.2f)\n",
              s.track_cpu_ms_median, s.track_cpu_ms_p95, s.extract_ms_median,
              s.extract_cpu_ms_median);
  // The same figures as multiples of ORB extraction: the per-frame cost beyond the features.
  const auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  std::printf("  x extract   median %.2f  p95 %.2f  (cpu median %.2f  p95 %.2f)\n",
              ratio(s.track_ms_median, s.extract_ms_median),
              ratio(s.track_ms_p95, s.extract_ms_median),
              ratio(s.track_cpu_ms_median, s.extract_cpu_ms_median),
              ratio(s.track_cpu_ms_p95, s.extract_cpu_ms_median));
  std::printf("fps           %.1f (wall %.1f s, mode %s%s)\n", s.fps, s.wall_s, a.mode.c_str(),
              a.deterministic ? ", deterministic" : "");
  if (a.realtime) {
    std::printf("real time     %d of %d frames handed over more than a frame late\n", s.late_frames,
                s.frames);
  }
  return 0;
}

}  // namespace

Command AddRun(CLI::App& parent) {
  std::shared_ptr<RunArgs> args;
  Command cmd = AddArgsCommand(parent, "run", "Run the monocular SLAM over a sequence folder",
                               RunMain, &args);
  cmd.app->add_option("SEQ_DIR", args->seq_dir,
                      "sequence folder (own/EuRoC, TUM or KITTI layout); required");
  cmd.app->add_option("--mode", args->mode, "ab (optical flow + ORB, default) or orb (baseline)")
      ->check(CLI::IsMember({"ab", "orb"}));
  cmd.app->add_option("-o,--output", args->traj, "trajectory file (TUM), default TRAJ.txt");
  cmd.app->add_option("--stats", args->stats, "per-frame statistics CSV");
  cmd.app->add_option("--settings", args->settings, "ORB-SLAM3 settings YAML (v1.0 or legacy)");
  cmd.app->add_option("--summary", args->summary,
                      "run summary JSON (frames, tracked, keyframes, map_points, maps, loops, "
                      "merges, relocalisations)");
  CLI::Option* deterministic =
      cmd.app->add_flag("--deterministic", args->deterministic,
                        "mapping in the tracking thread; byte-identical output");
  cmd.app
      ->add_flag("--realtime", args->realtime,
                 "hand each frame over at its timestamp, as a live camera would (threaded runner)")
      ->excludes(deterministic);
  cmd.app->add_flag("--quiet", args->quiet, "only warnings and the summary");
  cmd.app->add_flag("--print-settings", args->print_settings,
                    "print the resolved settings (file values and defaults marked) and exit");
  // Regenerates docs/settings.md: abslam run --settings-doc > docs/settings.md
  cmd.app->add_flag("--settings-doc", args->settings_doc, "")->group("");
  return cmd;
}

}  // namespace abslam::cli
