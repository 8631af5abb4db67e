#include "slam/match/flow_matcher.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <string>

#include "slam/match/keypoint_grid.h"
#include "slam/match/klt_backend.h"
#include "slam/util/error.h"

namespace abslam {

void FlowOptions::Check() const {
  Require(gaussian_kernel >= 1 && gaussian_kernel % 2 == 1 && gaussian_kernel <= 31,
          "Flow.gaussianKernel: expected an odd integer in [1, 31], got " +
              std::to_string(gaussian_kernel));
  Require(gaussian_sigma > 0.0 && gaussian_sigma <= 10.0,
          "Flow.gaussianSigma: expected a real in (0, 10], got " + std::to_string(gaussian_sigma));
  Require(window >= 5 && window % 2 == 1 && window <= 61,
          "Flow.window: expected an odd integer in [5, 61], got " + std::to_string(window));
  Require(pyramid_levels >= 0 && pyramid_levels <= 6,
          "Flow.levels: expected an integer in [0, 6], got " + std::to_string(pyramid_levels));
  Require(
      max_iterations >= 1 && max_iterations <= 100,
      "Flow.maxIterations: expected an integer in [1, 100], got " + std::to_string(max_iterations));
  Require(epsilon > 0.0, "Flow.epsilon: expected a real > 0");
  Require(fb_threshold_px > 0.0 && fb_threshold_px <= 10.0,
          "Flow.fbThreshold: expected a real in (0, 10] pixels, got " +
              std::to_string(fb_threshold_px));
  Require(
      snap_radius_px >= 0.0 && snap_radius_px <= 20.0,
      "Flow.snapRadius: expected a real in [0, 20] pixels, got " + std::to_string(snap_radius_px));
}

namespace {

std::unique_ptr<const KltBackend> MakeKlt(const FlowOptions& options) {
  options.Check();
  KltBackendOptions klt;
  klt.window = options.window;
  klt.pyramid_levels = options.pyramid_levels;
  klt.epsilon = options.epsilon;
  return options.opencv_klt ? MakeOpenCvKlt(klt) : MakeOwnKlt(klt);
}

}  // namespace

FlowMatcher::FlowMatcher(const FlowOptions& options) : options_(options), klt_(MakeKlt(options)) {}

FlowMatcher::~FlowMatcher() = default;

void FlowMatcher::PushFrame(const cv::Mat& grey) {
  CV_Assert(grey.type() == CV_8UC1);
  has_previous_ = has_current_ && image_size_ == grey.size();
  cur_ = 1 - cur_;
  FrameImages& f = Cur();
  grey.copyTo(f.grey);
  f.Forget();
  global_shift_.reset();
  image_size_ = grey.size();
  has_current_ = true;
}

const cv::Mat& FlowMatcher::Filtered(FrameImages* f) const {
  if (!f->has_filtered) {
    if (options_.gaussian_enabled && options_.gaussian_kernel > 1) {
      const cv::Size k(options_.gaussian_kernel, options_.gaussian_kernel);
      cv::GaussianBlur(f->grey, f->filtered, k, options_.gaussian_sigma, options_.gaussian_sigma,
                       cv::BORDER_REFLECT_101);
    } else {
      f->filtered = f->grey;
    }
    f->has_filtered = true;
  }
  return f->filtered;
}

const std::vector<cv::Mat>& FlowMatcher::Pyramid(FrameImages* f) const {
  if (!f->has_pyramid) {
    klt_->BuildPyramid(Filtered(f), &f->pyramid);
    f->has_pyramid = true;
  }
  return f->pyramid;
}

namespace {

// Scale of the phase correlation's images: an area of about 160 x 120 pixels, downsampled
// with INTER_AREA. The shift it measures is a bump's whole-image motion, tens of pixels at full
// size; a quarter-size 640 x 480 frame measures it to about a pixel, at a quarter of the DFT
// cost of a half-size one. By area rather than width, so that a wide, short image (KITTI) keeps
// enough rows.
double SmallScale(cv::Size size) {
  constexpr double kArea = 160.0 * 120.0;
  return std::min(1.0, std::sqrt(kArea / std::max(1, size.area())));
}

}  // namespace

const cv::Mat& FlowMatcher::Small(FrameImages* f) const {
  if (!f->has_small && options_.global_shift && !f->grey.empty()) {
    const double scale = SmallScale(f->grey.size());
    cv::resize(Filtered(f), resized_, cv::Size(), scale, scale, cv::INTER_AREA);
    if (hanning_.size() != resized_.size())
      cv::createHanningWindow(hanning_, resized_.size(), CV_32F);
    resized_.convertTo(f->small, CV_32F);
    cv::multiply(f->small, hanning_, f->small);
    f->spectrum.release();
    f->has_small = true;
  }
  return f->small;
}

namespace {

// Weighted centroid of the non-negative correlation values in a 5x5 window around the peak,
// wrapping around the borders (the correlation is circular); its sum is the peak's response.
cv::Point2d PeakCentroid(const cv::Mat& corr, cv::Point peak, double* response) {
  constexpr int kHalf = 2;
  double sum = 0.0, sx = 0.0, sy = 0.0;
  for (int dy = -kHalf; dy <= kHalf; ++dy) {
    const int y = (peak.y + dy + corr.rows) % corr.rows;
    for (int dx = -kHalf; dx <= kHalf; ++dx) {
      const int x = (peak.x + dx + corr.cols) % corr.cols;
      const double v = std::max(0.0f, corr.at<float>(y, x));
      sum += v;
      sx += v * (peak.x + dx);
      sy += v * (peak.y + dy);
    }
  }
  *response = sum;
  if (sum <= 0.0) return cv::Point2d(peak);
  return {sx / sum, sy / sum};
}

// Phase correlation: the normalised cross-power spectrum conj(F_a) F_b transforms back to a
// peak at the shift from a to b. Spectra are computed on first use and kept by the caller.
std::optional<cv::Point2d> PhaseShift(const cv::Mat& small_a, cv::Mat* spectrum_a,
                                      const cv::Mat& small_b, cv::Mat* spectrum_b,
                                      double min_response) {
  if (spectrum_a->empty()) cv::dft(small_a, *spectrum_a, cv::DFT_COMPLEX_OUTPUT);
  if (spectrum_b->empty()) cv::dft(small_b, *spectrum_b, cv::DFT_COMPLEX_OUTPUT);
  cv::Mat cross(spectrum_b->size(), CV_32FC2);
  for (int y = 0; y < cross.rows; ++y) {
    const auto* a = spectrum_a->ptr<cv::Vec2f>(y);
    const auto* b = spectrum_b->ptr<cv::Vec2f>(y);
    auto* c = cross.ptr<cv::Vec2f>(y);
    for (int x = 0; x < cross.cols; ++x) {
      const float re = a[x][0] * b[x][0] + a[x][1] * b[x][1];
      const float im = a[x][0] * b[x][1] - a[x][1] * b[x][0];
      const float mag = std::sqrt(re * re + im * im);
      const float inv = mag > 1e-20f ? 1.0f / mag : 0.0f;
      c[x] = cv::Vec2f(re * inv, im * inv);
    }
  }
  cv::Mat corr;
  cv::idft(cross, corr, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  cv::Point peak;
  cv::minMaxLoc(corr, nullptr, nullptr, nullptr, &peak);
  double response = 0.0;
  cv::Point2d shift = PeakCentroid(corr, peak, &response);
  if (!(response >= min_response)) return std::nullopt;
  // Circular: a peak past the middle is a negative shift.
  if (shift.x > corr.cols / 2.0) shift.x -= corr.cols;
  if (shift.y > corr.rows / 2.0) shift.y -= corr.rows;
  return shift;
}

}  // namespace

std::optional<cv::Point2d> FlowMatcher::ShiftFrom(FrameImages* from) const {
  if (!options_.global_shift) return std::nullopt;
  const cv::Mat& from_small = Small(from);
  const cv::Mat& cur_small = Small(&Cur());
  if (from_small.empty() || from_small.size() != cur_small.size()) return std::nullopt;
  const std::optional<cv::Point2d> shift = PhaseShift(
      from_small, &from->spectrum, cur_small, &Cur().spectrum, options_.global_shift_min_response);
  if (!shift) return std::nullopt;
  return *shift / SmallScale(image_size_);
}

std::optional<cv::Point2d> FlowMatcher::GlobalShift() const {
  if (!has_previous_) return std::nullopt;
  if (!global_shift_) global_shift_ = ShiftFrom(&Prev());
  return *global_shift_;
}

void FlowMatcher::Prepare() {
  if (!has_previous_) return;
  Pyramid(&Prev());
  Pyramid(&Cur());
  GlobalShift();
}

void FlowMatcher::KeepAnchor() {
  if (!has_current_) return;
  // The grey image only: the anchor's small image is made again if ever needed (a recovery).
  Cur().grey.copyTo(anchor_.grey);
  anchor_.Forget();
  has_anchor_ = true;
}

std::optional<cv::Point2d> FlowMatcher::ShiftFromAnchor() const {
  if (!has_anchor_) return std::nullopt;
  return ShiftFrom(&anchor_);
}

std::vector<FlowMatch> FlowMatcher::Track(const std::vector<FlowQuery>& queries,
                                          const std::vector<cv::KeyPoint>& cur_keypoints,
                                          const SnapConfirm& confirmed) const {
  std::vector<FlowMatch> out;
  if (!has_previous_ || queries.empty()) return out;
  const size_t n = queries.size();
  std::vector<cv::Point2f> prev(n), cur(n);
  for (size_t i = 0; i < n; ++i) {
    prev[i] = queries[i].uv_prev;
    cur[i] = queries[i].uv_predicted;
  }
  std::vector<uchar> status;
  const std::vector<cv::Mat>& prev_pyramid = Pyramid(&Prev());
  const std::vector<cv::Mat>& cur_pyramid = Pyramid(&Cur());
  klt_->Track(prev_pyramid, cur_pyramid, prev, &cur, &status, options_.max_iterations);
  // Where the prediction was given and the track failed, retry from zero motion: under a bump
  // the constant-velocity guess can be further off than no guess at all.
  std::vector<int> retry;
  for (size_t i = 0; i < n; ++i) {
    if (!status[i] && queries[i].uv_predicted != queries[i].uv_prev)
      retry.push_back(static_cast<int>(i));
  }
  if (!retry.empty()) {
    std::vector<cv::Point2f> p2(retry.size()), c2(retry.size());
    for (size_t k = 0; k < retry.size(); ++k) p2[k] = c2[k] = prev[retry[k]];
    std::vector<uchar> s2;
    klt_->Track(prev_pyramid, cur_pyramid, p2, &c2, &s2, options_.max_iterations);
    for (size_t k = 0; k < retry.size(); ++k) {
      if (s2[k]) {
        status[retry[k]] = 1;
        cur[retry[k]] = c2[k];
      }
    }
  }
  // Snapping, then the forward-backward check on the tracks the snap does not confirm.
  const float snap = static_cast<float>(options_.snap_radius_px);
  KeypointGrid grid(cur_keypoints, image_size_, std::max(4.0f, 2.0f * snap));
  const bool by_snap = confirmed && !options_.backward_snapped;
  std::vector<FlowMatch> tracked;  // inside the image, in query order
  std::vector<int> unconfirmed;    // indices into `tracked` that need the backward pass
  std::vector<cv::Point2f> fwd, back;
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2f& c = cur[i];
    if (!status[i] || c.x < 0.f || c.y < 0.f || c.x > image_size_.width - 1.f ||
        c.y > image_size_.height - 1.f) {
      continue;
    }
    FlowMatch m;
    m.query = static_cast<int>(i);
    m.uv_cur = c;
    m.keypoint = snap > 0.f ? grid.Nearest(c, snap) : -1;
    if (by_snap && m.keypoint >= 0 && confirmed(m.query, m.keypoint)) {
      m.fb_error_px = -1.f;
    } else {
      unconfirmed.push_back(static_cast<int>(tracked.size()));
      fwd.push_back(c);
    }
    tracked.push_back(m);
  }
  std::vector<uchar> back_status;
  if (!fwd.empty()) {
    // The backward pass starts from the tracked position itself, with no hint: seeding it with
    // the original point would let a wrong forward track confirm itself. Fewer iterations
    // suffice because a good track lands back within a fraction of a pixel.
    back = fwd;
    klt_->Track(cur_pyramid, prev_pyramid, fwd, &back, &back_status,
                std::min(options_.max_iterations, 10));
  }
  std::vector<bool> drop(tracked.size(), false);
  for (size_t k = 0; k < unconfirmed.size(); ++k) {
    FlowMatch& m = tracked[unconfirmed[k]];
    const cv::Point2f d = back[k] - prev[m.query];
    m.fb_error_px = std::sqrt(d.x * d.x + d.y * d.y);
    drop[unconfirmed[k]] = !back_status[k] || m.fb_error_px > options_.fb_threshold_px;
  }
  out.reserve(tracked.size());
  for (size_t k = 0; k < tracked.size(); ++k) {
    if (!drop[k]) out.push_back(tracked[k]);
  }
  return out;
}

std::vector<int> SelectSpreadPoints(const std::vector<cv::Point2f>& uv,
                                    const std::vector<float>& score, cv::Size image_size,
                                    int budget, int grid_cols, int grid_rows) {
  CV_Assert(uv.size() == score.size());
  std::vector<int> selected;
  if (budget <= 0 || uv.empty()) return selected;
  if (static_cast<size_t>(budget) >= uv.size()) {
    selected.resize(uv.size());
    std::iota(selected.begin(), selected.end(), 0);
    return selected;
  }
  std::vector<std::vector<int>> cells(static_cast<size_t>(grid_cols * grid_rows));
  for (size_t i = 0; i < uv.size(); ++i) {
    const int cx = std::clamp(static_cast<int>(uv[i].x * grid_cols / std::max(1, image_size.width)),
                              0, grid_cols - 1);
    const int cy = std::clamp(
        static_cast<int>(uv[i].y * grid_rows / std::max(1, image_size.height)), 0, grid_rows - 1);
    cells[cy * grid_cols + cx].push_back(static_cast<int>(i));
  }
  for (auto& c : cells) {
    std::stable_sort(c.begin(), c.end(), [&](int a, int b) { return score[a] > score[b]; });
  }
  // Round robin over the cells: every cell gives its best point before any gives a second.
  selected.reserve(budget);
  for (size_t rank = 0; static_cast<int>(selected.size()) < budget; ++rank) {
    bool any = false;
    for (const auto& c : cells) {
      if (rank < c.size()) {
        selected.push_back(c[rank]);
        any = true;
        if (static_cast<int>(selected.size()) == budget) break;
      }
    }
    if (!any) break;
  }
  return selected;
}

}  // namespace abslam
