// What an external system is given for one run: the placeholder values of its argv, and the
// files the harness writes into the run folder when the sequence lacks them (ORB-SLAM3's ns times
// file, a TUM rgb.txt, ORB-SLAM3 settings, an EuRoC-shaped view of a KITTI folder, and DSO's
// camera.txt with its image view). The sequence folder itself is never written to: it may be
// shared by other jobs or read-only.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "slam/geometry/camera.h"
#include "tools/suite/system.h"

namespace abslam::suite {

struct SequenceView {
  std::filesystem::path dir;  // absolute
  std::string layout;         // euroc | tum | kitti
  PinholeCamera camera;
  double fps = 30.0;
  std::vector<int64_t> timestamps_ns;         // per frame
  std::vector<std::filesystem::path> images;  // absolute, per frame
  std::vector<double> TimesSeconds() const;
};

// Opens the sequence (slam/io). Throws InputError.
SequenceView ReadSequenceView(const std::filesystem::path& dir);

// The placeholder values for a run in `out_dir`; writes the files it needs there.
PlaceholderValues PrepareRunInputs(const SystemSpec& system, const SequenceView& seq,
                                   const std::filesystem::path& out_dir, int seed, int repeat);

// ORB-SLAM3 settings (File.version 1.0) for a pinhole camera.
std::string OrbSlam3SettingsText(const PinholeCamera& camera, double fps);

// DSO's camera.txt: "Pinhole fx fy cx cy 0" (or RadTan with k1 k2 p1 p2), the image size, no
// rectification, the output size. Pixel values in OpenCV's convention (centre of the top-left
// pixel at 0,0), which DSO takes as given for absolute values.
std::string DsoCameraText(const PinholeCamera& camera);

}  // namespace abslam::suite
