// Contact sheet for `generate --preview`: a PNG mosaic of evenly spaced frames, each labelled
// with its timestamp (seconds). Written atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace abslam::sim {

struct ContactSheetOptions {
  int max_frames = 12;  // evenly spaced picks from the frames given
  int columns = 4;
  int thumb_width = 320;  // pixels; height keeps the aspect ratio
  std::string title;      // optional line on top (scenario name, conditions)
  void Check() const;
};

// Mosaic of the given images (grey or BGR) with one label under each; picks evenly spaced
// frames when there are more than max_frames.
cv::Mat MakeContactSheet(const std::vector<cv::Mat>& images, const std::vector<std::string>& labels,
                         const ContactSheetOptions& options = {});

// Reads the frames (PNG files), labels them "t = <s> s" from timestamps_ns, writes out_png.
// Throws InputError naming a file that cannot be read or written.
void WriteContactSheet(const std::vector<std::filesystem::path>& image_paths,
                       const std::vector<int64_t>& timestamps_ns,
                       const std::filesystem::path& out_png,
                       const ContactSheetOptions& options = {});

// Same for frames already in memory.
void WriteContactSheet(const std::vector<cv::Mat>& images,
                       const std::vector<int64_t>& timestamps_ns,
                       const std::filesystem::path& out_png,
                       const ContactSheetOptions& options = {});

}  // namespace abslam::sim
