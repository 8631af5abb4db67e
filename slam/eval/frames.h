// The frames a run was given, for `abslam eval`: completion counts tracked frames against them
// and the ATE % path length covers their span (docs/evaluation.md#completion). Real datasets
// record ground truth at 100-200 Hz, far above the camera rate, so the ground truth's poses do
// not stand for the frames there.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace abslam::eval {

// The frame timestamps of a sequence folder in seconds, ascending, in any layout `run` reads
// (this project's, EuRoC, TUM, KITTI; slam/io/sequence.h). Throws InputError naming the folder.
std::vector<double> SequenceFrameTimestamps(const std::filesystem::path& sequence_dir);

// A frame list: one frame per line, its timestamp in seconds as the first field (KITTI's
// times.txt, TUM's rgb.txt); '#' comments and blank lines skipped. Throws InputError naming the
// file and line on a field that is not a number, or stamps out of order; or when no frame is
// listed.
std::vector<double> ParseFrameTimestamps(const std::string& text, const std::string& name);
std::vector<double> ReadFrameTimestamps(const std::filesystem::path& path);

}  // namespace abslam::eval
