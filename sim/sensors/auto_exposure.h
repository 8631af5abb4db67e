// Auto-exposure as a real camera does it: it meters the mean brightness of a finished frame,
// and the exposure it settles on reaches the sensor `lag_frames` frames later, moved only in
// whole steps of `step_ev` and only part of the way (`speed`) per frame. Brightness therefore
// changes between frames when the scene does (entering shade, a bump pitching the view to the
// sky). Exposure time goes up to max_exposure_ms first, then gain up to max_gain.
#pragma once

#include <cstdint>
#include <deque>
#include <opencv2/core.hpp>

#include "sim/sensors/photometric_chain.h"

namespace abslam::sim {

class AutoExposure {
 public:
  // initial: the setting of the first frames (before any metering reaches the sensor).
  AutoExposure(const AutoExposureOptions& options, const ExposureSetting& initial,
               const ResponseCurve& response);
  // The setting of the next frame.
  ExposureSetting Next() const;
  // Meters the frame just made with Next(); its effect starts lag_frames frames later. A
  // disabled controller keeps the initial setting.
  void Observe(const cv::Mat& frame8);
  // Mean of a grey frame on a 4-pixel grid (the metering), fraction of 255.
  static double Meter(const cv::Mat& frame8);

 private:
  AutoExposureOptions options_;
  ResponseCurve response_;
  double log2_total_;                     // log2(exposure_ms x gain) the controller holds
  std::deque<ExposureSetting> pipeline_;  // settings decided, not yet on the sensor
  ExposureSetting current_;
  ExposureSetting FromLog2(double log2_total) const;
};

}  // namespace abslam::sim
