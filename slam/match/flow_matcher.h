// Optical-flow inter-frame matching, the ORB-SLAM3AB addition (paper section II):
// pyramidal KLT on Gaussian-filtered grey images, a forward-backward check, and snapping of
// each tracked point to the nearest ORB keypoint of the current frame so that it inherits a
// descriptor, an octave and an angle. Pixels are measured (distorted) image coordinates.
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace abslam {

class KltBackend;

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
  // Flow.globalShift: phase correlation of the two frames, downsampled to an area of about
  // 160 x 120 pixels, gives the dominant image shift (mostly the inter-frame rotation) for
  // seeding KLT where the motion model is wrong: a vibration sampled at the frame rate is
  // aliased, so the constant-velocity guess can point the other way, farther off than the
  // pyramid reaches.
  bool global_shift = true;
  double global_shift_min_response = 0.2;  // phaseCorrelate's peak response below: no estimate
  // Flow.opencvKlt: KLT by OpenCV's calcOpticalFlowPyrLK (fixed point, pyramids with derivative
  // images) or the flow path's own kernel (klt.h, float, about 2.5x faster per pass), chosen
  // once when the matcher is made (klt_backend.h). On the same frames and points the two keep
  // the same tracks to about a ten-thousandth of a pixel, but a shaken run amplifies any
  // difference, and over the seeded bumpy drives the own kernel loses more runs than OpenCV's;
  // OpenCV's stays the default (docs/performance.md).
  bool opencv_klt = true;
  // Flow.backwardSnapped: the backward (forward-backward) pass also for tracks whose snap the
  // caller confirms (FlowMatcher::Track's `confirmed`; the KLT seeds confirm a seed that ends on
  // a keypoint with an agreeing descriptor). Off, such a track is taken on its snap and the
  // backward pass runs on the others only: cheaper, but over the seeded bumpy drives it loses
  // runs that the check on every track completes, so the check stays on by default
  // (docs/performance.md). The flow path confirms none of its own tracks.
  bool backward_snapped = true;
  void Check() const;  // throws InputError naming "Flow.<key>"
};

struct FlowQuery {
  cv::Point2f uv_prev;  // where the point was in the previous frame
  cv::Point2f
      uv_predicted;  // initial guess in the current frame (e.g. motion model); = uv_prev if none
};

struct FlowMatch {
  int query = -1;           // index into the queries
  cv::Point2f uv_cur;       // tracked position in the current frame
  int keypoint = -1;        // nearest current keypoint within snap radius, -1 = flow-only
  float fb_error_px = 0.f;  // -1: confirmed by its snap, no backward pass
};

// Whether the snap of a forward track to `keypoint` (a current keypoint) confirms the track of
// query `query`, e.g. because the descriptors agree.
using SnapConfirm = std::function<bool(int query, int keypoint)>;

class FlowMatcher {
 public:
  explicit FlowMatcher(const FlowOptions& options);
  ~FlowMatcher();

  // Makes `grey` the current frame (copied into a kept buffer); the old current frame becomes
  // the previous one. Call once per input frame, in order. The Gaussian filter, the KLT
  // pyramid and the phase correlation's small image are made on first use and kept, so a frame
  // the flow path never looks at (a calm road) costs the copy only. Buffers are reused from
  // frame to frame.
  void PushFrame(const cv::Mat& grey);
  bool HasPrevious() const { return has_previous_; }
  // Makes now what Track and GlobalShift would make on first use for the current frame pair:
  // both pyramids and the phase correlation (its result is kept for GlobalShift). Lets a
  // caller run this on another thread while it extracts ORB features from the same frame; the
  // results are the same bytes as when made on demand.
  void Prepare();
  // Forgets the previous frame (after a reset or a skipped/corrupt frame).
  void ResetPrevious() { has_previous_ = false; }

  // Tracks the queries from the previous into the current frame. Only successful tracks are
  // returned, each lying inside the image and passing the forward-backward check or, when
  // `confirmed` is given (and Flow.backwardSnapped is off), confirmed by its snap: the backward
  // pass, about half of the KLT's cost, then runs on the unconfirmed tracks only.
  // `cur_keypoints` are the current frame's ORB keypoints, for snapping.
  std::vector<FlowMatch> Track(const std::vector<FlowQuery>& queries,
                               const std::vector<cv::KeyPoint>& cur_keypoints,
                               const SnapConfirm& confirmed = {}) const;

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
  // One frame's images, each made when first needed. `grey` is the frame's own copy.
  struct FrameImages {
    cv::Mat grey, filtered, small, spectrum;  // small: CV_32F, spectrum: CV_32FC2
    std::vector<cv::Mat> pyramid;             // built by klt_ (KltBackend)
    bool has_filtered = false, has_pyramid = false, has_small = false;
    void Forget() { has_filtered = has_pyramid = has_small = false, spectrum.release(); }
  };
  const cv::Mat& Filtered(FrameImages* f) const;
  const std::vector<cv::Mat>& Pyramid(FrameImages* f) const;
  const cv::Mat& Small(FrameImages* f) const;  // empty with Flow.globalShift off
  // Phase-correlation shift from `from` to the current frame; GlobalShift and ShiftFromAnchor
  // differ only in where they start.
  std::optional<cv::Point2d> ShiftFrom(FrameImages* from) const;
  FrameImages& Cur() const { return frames_[cur_]; }
  FrameImages& Prev() const { return frames_[1 - cur_]; }

  FlowOptions options_;
  std::unique_ptr<const KltBackend> klt_;  // Flow.opencvKlt's choice
  // The previous and the current frame (they swap roles at each PushFrame) and the anchor.
  mutable FrameImages frames_[2], anchor_;
  int cur_ = 0;
  bool has_anchor_ = false;
  // GlobalShift of the current frame pair, once computed (reset by PushFrame).
  mutable std::optional<std::optional<cv::Point2d>> global_shift_;
  mutable cv::Mat hanning_, resized_;  // the phase correlation's window and scratch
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
