// abslam shake: an exactly shaken copy of a recorded sequence with ground truth, in the
// input's layout (the method is in sim/shake/shake.h and docs/simulator.md).
#include <spdlog/spdlog.h>

#include <memory>

#include <cstdio>
#include <filesystem>

#include "sim/shake/shake.h"
#include "slam/util/error.h"
#include "tools/abslam/command.h"
#include "tools/abslam/output_paths.h"

namespace abslam::cli {

Command AddShake(CLI::App& parent) {
  struct Args {
    std::string in, out;
    ShakeOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  Command cmd;
  cmd.app = parent.add_subcommand(
      "shake",
      "write an exactly shaken copy of a real sequence (rotation about the optical centre, "
      "exposure blur, margin crop, ground truth composed), in the input's layout");
  CLI::App* app = cmd.app;
  app->add_option("SEQ_DIR", a->in, "sequence folder with groundtruth.txt (KITTI, EuRoC/own, TUM)")
      ->required();
  app->add_option("-o,--output", a->out, "output folder (must not exist)")->required();
  app->add_option("--amp-deg", a->options.vibration.amplitude_deg,
                  "peak pitch of the vibration, degrees")
      ->required();
  app->add_option("--seed", a->options.vibration.seed, "vibration seed")->capture_default_str();
  app->add_option("--exposure-ms", a->options.exposure_ms, "exposure time of the shaken camera")
      ->capture_default_str();
  app->add_option("--subframes", a->options.subframes,
                  "warps averaged per frame (0 = from the exposure)")
      ->capture_default_str();
  app->add_flag("--quiet", a->quiet, "no progress output");
  cmd.run = [a] {
    if (a->quiet) spdlog::set_level(spdlog::level::warn);
    Require(!std::filesystem::exists(a->out),
            "-o " + a->out + ": already exists (shake never overwrites)");
    RequireCreatableFolder(a->out, "-o");
    const ShakeSummary s = MapFilesystemErrors(
        "shake -o " + a->out, [&] { return ShakeSequence(a->in, a->out, a->options); });
    if (!a->quiet) {
      std::printf(
          "shaken %d frames (%s) -> %s: peak pitch %.3f deg, yaw %.3f, roll %.3f; crop %d x %d px, "
          "%dx%d\n",
          s.frames, s.layout.c_str(), a->out.c_str(), s.peak_pitch_deg, s.peak_yaw_deg,
          s.peak_roll_deg, s.margin_x, s.margin_y, s.camera_out.width, s.camera_out.height);
    }
    return 0;
  };
  return cmd;
}

}  // namespace abslam::cli
