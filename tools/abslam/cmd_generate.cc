// abslam generate SCENARIO.yaml -o SEQ_DIR: a thin shell over sim::GenerateSequence
// (sim/generate/generate.h) writing through sim::SequenceWriter. It parses the options, applies
// the scenario overrides, draws the progress bar, and turns SIGINT/SIGTERM into an aborted
// sequence (the partial output is removed) and exit code 128 + signal.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "sim/generate/generate.h"
#include "sim/generate/preview_sink.h"
#include "sim/scenario/scenario.h"
#include "sim/writer/sequence_writer.h"
#include "tools/abslam/command.h"

namespace abslam::cli {
namespace {

std::atomic<int> g_signal{0};
extern "C" void OnGenerateSignal(int sig) { g_signal.store(sig); }

struct GenerateArgs {
  std::string scenario;
  std::string out;
  std::optional<double> shake, duration;
  std::optional<uint64_t> seed;
  bool quiet = false, force = false;
  std::string preview;  // contact sheet PNG, beside the sequence
  sim::GenerateOptions options;
};

void Progress(int64_t frame, int64_t total, double s_m) {
  if (frame % 10 != 0 && frame + 1 != total) return;
  const int width = 30;
  const int filled = total > 0 ? int(width * std::min<int64_t>(frame + 1, total) / total) : 0;
  std::fprintf(stderr, "\rgenerate [%s%s] frame %lld/%lld  %.0f m",
               std::string(size_t(filled), '=').c_str(),
               std::string(size_t(width - filled), ' ').c_str(), static_cast<long long>(frame) + 1,
               static_cast<long long>(total), s_m);
  std::fflush(stderr);
}

int RunGenerate(const GenerateArgs& args) {
  sim::Scenario scenario = sim::LoadScenario(args.scenario);
  sim::ApplyOverrides({args.shake, args.seed, args.duration}, &scenario);
  sim::WriterOptions wopt;
  wopt.force = args.force;
  sim::SequenceWriter writer(args.out, wopt);
  std::signal(SIGINT, OnGenerateSignal);
  std::signal(SIGTERM, OnGenerateSignal);

  sim::GenerateOptions options = args.options;
  options.interrupt = &g_signal;
  const bool show = !args.quiet && ::isatty(2);
  if (show) options.progress = Progress;
  std::optional<sim::PreviewSink> preview;
  if (!args.preview.empty()) preview.emplace(writer, scenario, args.preview);
  sim::FrameSink& sink = preview ? static_cast<sim::FrameSink&>(*preview) : writer;

  const sim::GenerateReport report = sim::GenerateSequence(scenario, options, sink);
  if (show) std::fprintf(stderr, "\n");
  if (report.interrupted_by != 0) {
    std::fprintf(stderr, "generate: interrupted by signal %d; the partial output was removed\n",
                 report.interrupted_by);
    return 128 + report.interrupted_by;
  }
  if (preview && !args.quiet) std::printf("generate: preview -> %s\n", args.preview.c_str());
  std::printf("generate: %s -> %s\n", sim::CostSummary(report, writer.encode_seconds()).c_str(),
              writer.out_dir().c_str());
  return 0;
}

}  // namespace

Command AddGenerate(CLI::App& parent) {
  Command cmd;
  auto args = std::make_shared<GenerateArgs>();
  sim::GenerateOptions& o = args->options;
#ifdef ABSLAM_DEFAULT_SCENES_ROOT
  o.scenes_root = ABSLAM_DEFAULT_SCENES_ROOT;
#endif
  // The render processes are forked while other threads of this process run (the vehicle's
  // set-up): glibc keeps malloc and stdio consistent across it, but GCC 12's AddressSanitizer
  // runtime has no fork handler (its allocator lock could be held by another thread), so
  // sanitizer builds render on threads unless told otherwise.
#if defined(__SANITIZE_ADDRESS__)
  o.render_processes = 0;
#else
  o.render_processes = 2;
#endif
  cmd.app = parent.add_subcommand(
      "generate", "simulate a scenario and write a sequence folder (docs/formats.md)");
  cmd.app->add_option("scenario", args->scenario, "scenario YAML (docs/formats.md)")->required();
  cmd.app->add_option("-o,--output", args->out, "sequence folder to write")->required();
  cmd.app->add_option("--shake", args->shake, "override shake.scale");
  cmd.app->add_option("--seed", args->seed, "override seed");
  cmd.app->add_option("--duration", args->duration, "override duration_s (seconds)");
  cmd.app->add_flag("--quiet", args->quiet, "no progress bar");
  cmd.app->add_flag("--force", args->force, "replace an existing output folder");
  cmd.app->add_flag("--depth", o.depth,
                    "also write metric depth (16-bit PNG, mm) under mav0/depth0");
  CLI::Option* preview =
      cmd.app
          ->add_option("--preview", args->preview,
                       "also write a contact sheet PNG of evenly spaced frames (default file: "
                       "SEQ_DIR-preview.png, beside the folder)")
          ->expected(0, 1);
  cmd.app
      ->add_option("--blur", o.blur,
                   "exposure blur: reproject (draw the mid-exposure pose, trace the other "
                   "sub-frames through its depth; default) or render (draw every sub-frame)")
      ->check(CLI::IsMember({"reproject", "render"}));
  cmd.app
      ->add_option("--max-subframe-step", o.max_subframe_step_px,
                   "blur sub-frames are thinned until consecutive ones move the image by at "
                   "most this many pixels (default 1.5; 0 = every one of the 9 poses)")
      ->check(CLI::NonNegativeNumber);
  cmd.app
      ->add_option(
          "--render-processes", o.render_processes,
          "render frames in this many worker processes, each on one thread (default 2, 0 in "
          "sanitizer builds; 0 = two render threads in this process sharing llvmpipe's "
          "rasteriser; the images are the same)")
      ->check(CLI::Range(0, 16));
  cmd.app->add_option("--scenes", o.scenes_root,
                      "folder holding scenes/<name> (default: the source tree's)");
  cmd.app->add_flag(
      "--placeholder-images", o.placeholder_images,
      "write flat placeholder images instead of rendering (tests of the non-visual outputs)");
  cmd.run = [args, preview] {
    if (preview->count() > 0 && args->preview.empty()) {
      std::string dir = args->out;
      while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
      args->preview = dir + "-preview.png";
    }
    return RunGenerate(*args);
  };
  return cmd;
}

}  // namespace abslam::cli
