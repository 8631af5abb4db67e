// Optical-flow inter-frame matching, the ORB-SLAM3AB addition (paper section II; issue 5):
// pyramidal KLT on Gaussian-filtered grey images, a forward-backward check, and snapping of
// each tracked point to the nearest ORB keypoint of the current frame so that it inherits a
// descriptor, an octave and an angle. Pixels are measured (distorted) image coordinates.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace abslam {

struct FlowOptions {
  int gaussian_kernel = 5;       // odd; the paper's Gaussian pre-filter of the flow path
  double gaussian_sigma = 1.0;   // > 0
  bool gaussian_enabled = true;  // ablation switch
  int window = 21;               // odd KLT window side in pixels
  int pyramid_levels = 3;        // maxLevel of the pyramid (levels above the base)
  int max_iterations = 30;
  double epsilon = 0.01;
  double fb_threshold_px = 1.0;  // forward-backward round-trip error limit
  double snap_radius_px = 3.0;   // attach to an ORB keypoint within this distance
  // Flow.globalShift: phase correlation of the two frames, downsampled to ~320 px wide, gives
  // the dominant image shift (mostly the inter-frame rotation) for seeding KLT where the motion
  // model is wrong: a vibration sampled at the frame rate is aliased, so the constant-velocity
  // guess can point the other way, farther off than the pyramid reaches.
  bool global_shift = true;
  double global_shift_min_response = 0.2;  // phaseCorrelate's peak response below: no estimate
  void Check() const;                      // throws InputError naming "Flow.<key>"
};

struct FlowQuery {
  cv::Point2f uv_prev;  // where the point was in the previous frame
  cv::Point2f
      uv_predicted;  // initial guess in the current frame (e.g. motion model); = uv_prev if none
};

struct FlowMatch {
  int query = -1;      // index into the queries
  cv::Point2f uv_cur;  // tracked position in the current frame
  int keypoint = -1;   // nearest current keypoint within snap radius, -1 = flow-only
  float fb_error_px = 0.f;
};

class FlowMatcher {
 public:
  explicit FlowMatcher(const FlowOptions& options);

  // Makes `grey` the current frame: filters it and builds its pyramid; the old current
  // frame becomes the previous one. Call once per input frame, in order.
  void PushFrame(const cv::Mat& grey);
  bool HasPrevious() const { return has_previous_; }
  // Forgets the previous frame (after a reset or a skipped/corrupt frame).
  void ResetPrevious() { has_previous_ = false; }

  // Tracks the queries from the previous into the current frame. Only successful tracks are
  // returned, each passing the forward-backward check and lying inside the image.
  // `cur_keypoints` are the current frame's ORB keypoints, for snapping.
  std::vector<FlowMatch> Track(const std::vector<FlowQuery>& queries,
                               const std::vector<cv::KeyPoint>& cur_keypoints) const;

  // Dominant image motion from the previous to the current frame in pixels (content at x in the
  // previous frame is near x + shift in the current one). Empty without a previous frame, with
  // Flow.globalShift off, or when the correlation peak is weak.
  std::optional<cv::Point2d> GlobalShift() const;
  // Keeps the current frame as the anchor (e.g. the last tracked frame); ShiftFromAnchor is then
  // GlobalShift from the anchor to whatever frame is current, however many frames later.
  void KeepAnchor();
  std::optional<cv::Point2d> ShiftFromAnchor() const;

  const FlowOptions& options() const { return options_; }

 private:
  // Phase-correlation shift from `from_small` (spectrum cached in *from_spectrum) to the
  // current frame; GlobalShift and ShiftFromAnchor differ only in where they start.
  std::optional<cv::Point2d> ShiftFrom(const cv::Mat& from_small, cv::Mat* from_spectrum) const;

  FlowOptions options_;
  std::vector<cv::Mat> prev_pyramid_, cur_pyramid_;
  // GlobalShift: the frames downsampled and Hann-windowed (CV_32F), and their spectra
  // (CV_32FC2, computed on first use and kept, so each frame is transformed once).
  cv::Mat prev_small_, cur_small_, hanning_;
  mutable cv::Mat prev_spectrum_, cur_spectrum_;
  cv::Mat anchor_small_;
  mutable cv::Mat anchor_spectrum_;
  double small_scale_ = 1.0;
  cv::Size image_size_;
  bool has_previous_ = false;
  bool has_current_ = false;
};

// Picks at most `budget` of the candidate points spread over a grid of the image, taking in
// each cell the highest score first (e.g. observations and track length), then filling up by
// score. Returns indices into `uv`, deterministic for equal input.
std::vector<int> SelectSpreadPoints(const std::vector<cv::Point2f>& uv,
                                    const std::vector<float>& score, cv::Size image_size,
                                    int budget, int grid_cols = 16, int grid_rows = 12);

}  // namespace abslam
