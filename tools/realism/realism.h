// Image statistics that tell a rendered sequence from real footage, and their comparison with a
// reference sequence (docs/camera.md, "Realism report"). Every statistic is computed the same
// way on both sequences, from the 8-bit grey frames alone:
//   noise: standard deviation against intensity, from the flattest 8x8 patches of each
//     intensity bin (a 3x3 second-difference filter cancels linear shading; the 10th percentile
//     of the patch estimates in a bin keeps the flat ones);
//   radial falloff: from the KLT tracks below, a point seen at radius r in one frame and r' in
//     the next changes brightness by V(r') / V(r) (the pair's common change removed); log V =
//     a r^2 + b r^4 fitted over all pairs, r = 1 at the corners (the falloff of the mean image
//     is reported beside it: it shows the scene's layout more than the lens);
//   gradient magnitudes: 3x3 Sobel, histogram, median and 90th percentile;
//   power spectrum slope: Hann-windowed centre square, radially averaged power, least-squares
//     slope of log power on log frequency between 1/64 and 1/4 cycles per pixel;
//   frame-to-frame change of the mean brightness: median and 90th percentile of |delta|;
//   ORB keypoint responses (FAST + Harris score of cv::ORB, 1000 per frame): median, 90th;
//   KLT forward-backward survival: Shi-Tomasi corners tracked to the next frame and back
//     (21x21, 3 levels); survivors come back within 1 px.
// Frames: a KITTI folder (image_0/ + times.txt), a sequence folder (mav0/cam0/data/) or a folder
// of PNGs. `frame_step` spaces the frame pairs (to compare at the same time step).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace abslam::realism {

struct ImageList {
  std::vector<std::filesystem::path> files;
  std::vector<double> times_s;  // empty when the folder has none
  std::string layout;           // kitti | euroc | folder
};
// InputError naming the folder when it holds no images.
ImageList ListImages(const std::filesystem::path& folder);
// Median time between frames, seconds (0 when unknown).
double MedianFrameInterval(const ImageList& list);

struct RealismOptions {
  int max_frames = 160;  // frames used (evenly from the start, after frame_step)
  int frame_step = 1;    // pairs (k, k + frame_step) for brightness change and KLT
  void Check() const;
};

struct Histogram {
  std::vector<double> edges;   // size = counts + 1
  std::vector<double> counts;  // normalised to sum 1
};

struct ImageStats {
  int frames = 0, width = 0, height = 0;
  std::vector<double> noise_intensity, noise_sigma;  // bin centres (grey), sigma (grey)
  std::vector<int> noise_patches;                    // patches per bin
  std::vector<double> falloff_radius, falloff;       // r / r_corner, V(r) from tracked points
  std::vector<double> mean_image_falloff;            // annuli of the mean image / centre disc
  double corner_falloff = 0.0;                       // V(1) from tracked points
  Histogram gradient;
  double gradient_median = 0.0, gradient_p90 = 0.0;
  std::vector<double> spectrum_freq, spectrum_power;  // cycles / pixel, mean power
  double spectrum_slope = 0.0;
  std::vector<double> brightness_change;  // |delta mean| per pair
  double brightness_change_median = 0.0, brightness_change_p90 = 0.0;
  Histogram orb_response;
  double orb_response_median = 0.0, orb_response_p90 = 0.0;
  double klt_survival = 0.0;
};

ImageStats ComputeStats(const ImageList& images, const RealismOptions& options);

struct Check {
  std::string statistic;  // e.g. "gradient_median"
  double value = 0.0, reference = 0.0;
  std::string tolerance;  // as written in docs/camera.md, e.g. "15 %"
  bool pass = false;
};
// The documented tolerances applied to (rendered, reference).
std::vector<Check> Compare(const ImageStats& rendered, const ImageStats& reference);

// JSON of both statistics and the checks.
std::string ReportJson(const ImageStats& rendered, const ImageStats& reference,
                       const std::vector<Check>& checks, const std::string& rendered_name,
                       const std::string& reference_name);
// realism.json, realism.png (all plots) and realism.html into out_dir (atomically each).
void WriteReport(const std::filesystem::path& out_dir, const ImageStats& rendered,
                 const ImageStats& reference, const std::vector<Check>& checks,
                 const std::string& rendered_name, const std::string& reference_name);

}  // namespace abslam::realism
