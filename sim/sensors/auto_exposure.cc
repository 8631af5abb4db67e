// Auto-exposure controller: metering, proportional step in log2 exposure, quantised, delayed.
#include "sim/sensors/auto_exposure.h"

#include <algorithm>
#include <cmath>

#include "slam/util/error.h"

namespace abslam::sim {

AutoExposure::AutoExposure(const AutoExposureOptions& options, const ExposureSetting& initial,
                           const ResponseCurve& response)
    : options_(options), response_(response), current_(initial) {
  options.Check();
  response.Check();
  log2_total_ = std::log2(initial.exposure_ms * initial.gain);
}

ExposureSetting AutoExposure::Next() const { return current_; }

double AutoExposure::Meter(const cv::Mat& frame8) {
  Require(frame8.type() == CV_8UC1, "AutoExposure::Meter: expected an 8-bit grey frame");
  uint64_t sum = 0, n = 0;
  for (int y = 2; y < frame8.rows; y += 4) {
    const uint8_t* row = frame8.ptr<uint8_t>(y);
    for (int x = 2; x < frame8.cols; x += 4) sum += row[x];
    n += uint64_t((frame8.cols + 1) / 4);
  }
  return n ? double(sum) / (255.0 * double(n)) : 0.0;
}

ExposureSetting AutoExposure::FromLog2(double log2_total) const {
  const double total = std::exp2(log2_total);
  ExposureSetting s;
  s.exposure_ms = std::clamp(total, options_.min_exposure_ms, options_.max_exposure_ms);
  s.gain = std::clamp(total / s.exposure_ms, 1.0, options_.max_gain);
  return s;
}

void AutoExposure::Observe(const cv::Mat& frame8) {
  if (!options_.enabled) return;
  // Error in linear light: the response curve is undone before comparing with the target.
  const double measured = std::max(response_.Inverse(std::max(Meter(frame8), 1e-3)), 1e-6);
  const double wanted = response_.Inverse(options_.target);
  // The exposure this frame needed, from the one it was made with (decisions still in the
  // pipeline do not count twice); the controller moves part of the way there.
  const double needed =
      std::log2(current_.exposure_ms * current_.gain) + std::log2(wanted / measured);
  double error = needed - log2_total_;
  if (std::abs(error) <= options_.dead_band_ev) error = 0.0;
  double proposal = log2_total_ + options_.speed * error;
  const double lo = std::log2(options_.min_exposure_ms),
               hi = std::log2(options_.max_exposure_ms * options_.max_gain);
  proposal = std::clamp(proposal, lo, hi);
  if (options_.step_ev > 0.0) {
    // Whole steps; at least one while the error is more than half a step.
    double steps = std::round((proposal - log2_total_) / options_.step_ev);
    if (steps == 0.0 && std::abs(error) > 0.5 * options_.step_ev) steps = error > 0 ? 1.0 : -1.0;
    proposal = log2_total_ + steps * options_.step_ev;
  }
  log2_total_ = std::clamp(proposal, lo, hi);
  pipeline_.push_back(FromLog2(log2_total_));
  // The setting decided now reaches the sensor lag_frames frames later; meanwhile the queue
  // holds the ones decided before.
  if (int(pipeline_.size()) > options_.lag_frames) {
    current_ = pipeline_.front();
    pipeline_.pop_front();
  }
}

}  // namespace abslam::sim
