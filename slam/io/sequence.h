// Reading monocular sequences: this project's folders (docs/formats.md#sequence-folder, EuRoC
// layout mav0/cam0 + sensor.yaml), TUM (rgb.txt + calib.yaml or camera.txt) and KITTI odometry
// (image_0/, times.txt, calib.txt with P0). Images are loaded lazily, one at a time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "slam/geometry/camera.h"

namespace abslam {

struct SequenceFrame {
  int64_t timestamp_ns = 0;          // from sequence start or as the dataset gives it
  std::filesystem::path image_path;  // absolute or relative to the working directory
};

// An index row left out because its timestamp is out of order (see OpenSequence).
struct SkippedRow {
  std::filesystem::path index;  // the index file (data.csv, rgb.txt, times.txt)
  int line = 0;                 // 1-based line in it
  int64_t timestamp_ns = 0;
  std::filesystem::path image_path;
  std::string reason;  // e.g. "timestamp 2.6 s is not after the previous one (2.7 s)"
};

struct Sequence {
  std::filesystem::path root;
  std::string layout;  // "euroc" (also this project's folders), "tum", "kitti"
  PinholeCamera camera;
  double fps = 30.0;
  bool rgb = false;                   // colour order of 3-channel images (Camera.RGB)
  std::vector<SequenceFrame> frames;  // strictly increasing timestamps
  std::vector<SkippedRow> skipped;    // isolated out-of-order rows, not in `frames`
  std::optional<std::filesystem::path> groundtruth_tum;  // TUM-format GT when the folder has one
};

// Detects the layout and reads the index and calibration. Throws InputError (naming the
// file, and the line) on a missing calibration, an empty folder or an unreadable index.
// Timestamps: an isolated out-of-order row (its stamp is not after the previous row's, and
// leaving out that one row, or the one before it, restores the order, with no other such row
// within kIsolationRows rows before it) is a recoverable fault: it is logged as a warning
// naming the file and line, left out of `frames` and listed in `skipped`. Any other
// non-monotonic index (runs of inverted rows, a reversed or shuffled file, inversions closer
// together) throws InputError naming the first line whose stamp is not after its predecessor.
constexpr int kIsolationRows = 10;
Sequence OpenSequence(const std::filesystem::path& dir);

// Loads one image as stored (grey or colour). Empty optional (and a warning through the
// logger) when the file is missing, unreadable or corrupt: the caller records a skipped frame.
std::optional<cv::Mat> LoadImage(const SequenceFrame& frame);

}  // namespace abslam
