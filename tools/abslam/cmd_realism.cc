// abslam realism SEQ --reference REAL_SEQ: image statistics of a rendered sequence against real
// footage (tools/realism/realism.h), as JSON and an HTML page with plots (docs/camera.md).
// Exit 0 when every statistic is within its tolerance, 1 when one is outside, 2 on bad input.
#include <cmath>
#include <cstdio>
#include <string>

#include "tools/abslam/command.h"
#include "tools/realism/realism.h"

namespace abslam::cli {
namespace {

struct RealismArgs {
  std::string sequence, reference, out;
  int frames = 160;
  int frame_step = 0;  // 0 = match the reference's frame interval
};

int RunRealism(const RealismArgs& a) {
  const realism::ImageList seq = realism::ListImages(a.sequence);
  const realism::ImageList ref = realism::ListImages(a.reference);
  realism::RealismOptions seq_options, ref_options;
  seq_options.max_frames = ref_options.max_frames = a.frames;
  seq_options.frame_step = a.frame_step;
  if (a.frame_step == 0) {
    // Temporal statistics at the same time step: a 30 fps rendering against 10 Hz footage
    // pairs every third frame.
    const double dt_seq = realism::MedianFrameInterval(seq);
    const double dt_ref = realism::MedianFrameInterval(ref);
    seq_options.frame_step =
        dt_seq > 0 && dt_ref > 0 ? std::max(1, int(std::lround(dt_ref / dt_seq))) : 1;
  }
  seq_options.max_frames = a.frames * seq_options.frame_step;
  const realism::ImageStats rs = realism::ComputeStats(seq, seq_options);
  const realism::ImageStats fs = realism::ComputeStats(ref, ref_options);
  const std::vector<realism::Check> checks = realism::Compare(rs, fs);
  const std::string out = a.out.empty() ? a.sequence + "-realism" : a.out;
  realism::WriteReport(out, rs, fs, checks, a.sequence, a.reference);
  int passed = 0;
  std::printf("%-28s %12s %12s %10s\n", "statistic", "rendered", "reference", "tolerance");
  for (const auto& c : checks) {
    std::printf("%-28s %12.4g %12.4g %10s %s\n", c.statistic.c_str(), c.value, c.reference,
                c.tolerance.c_str(), c.pass ? "within" : "OUTSIDE");
    passed += c.pass ? 1 : 0;
  }
  std::printf("realism: %d of %zu within tolerance (frame step %d) -> %s/realism.html\n", passed,
              checks.size(), seq_options.frame_step, out.c_str());
  return passed == int(checks.size()) ? 0 : 1;
}

}  // namespace

Command AddRealism(CLI::App& parent) {
  std::shared_ptr<RealismArgs> args;
  Command cmd = AddArgsCommand(
      parent, "realism",
      "image statistics of a rendered sequence against real footage (docs/camera.md)", RunRealism,
      &args);
  cmd.app->add_option("sequence", args->sequence, "rendered sequence folder")->required();
  cmd.app
      ->add_option("--reference", args->reference,
                   "real sequence: KITTI folder (image_0/, times.txt), sequence folder or PNGs")
      ->required();
  cmd.app->add_option("-o,--output", args->out,
                      "report folder (default SEQ-realism): realism.json, realism.html, "
                      "realism.png");
  cmd.app->add_option("--frames", args->frames, "frames of each sequence used")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  cmd.app
      ->add_option("--frame-step", args->frame_step,
                   "rendered frames between the pairs of temporal statistics (default: the "
                   "reference's frame interval)")
      ->check(CLI::Range(0, 100));
  return cmd;
}

}  // namespace abslam::cli
