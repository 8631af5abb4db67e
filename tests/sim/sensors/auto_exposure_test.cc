// Auto-exposure: converges to the target, acts after its lag, moves in steps.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "sim/sensors/auto_exposure.h"
#include "sim/sensors/photometric_chain.h"

namespace abslam::sim {
namespace {

TEST(AutoExposure, ConvergesWithLagAndSteps) {
  PhotometricOptions po;
  po.response.type = "gamma";
  const PhotometricChain chain(po, 64, 48, 31.5, 23.5);
  AutoExposureOptions ao;
  ao.enabled = true;
  ao.lag_frames = 2;
  ao.step_ev = 0.25;
  ao.target = 0.4;
  AutoExposure ae(ao, {5.0, 1.0}, po.response);
  const cv::Mat dark(48, 64, CV_32F, cv::Scalar(0.02f));
  std::vector<double> totals;
  for (int k = 0; k < 40; ++k) {
    const ExposureSetting s = ae.Next();
    totals.push_back(s.exposure_ms * s.gain);
    ae.Observe(chain.Apply(dark, s, k, 0));
  }
  // The first metering reaches the sensor at frame 1 + lag = 3.
  EXPECT_EQ(totals[1], 5.0);
  EXPECT_EQ(totals[2], 5.0);
  EXPECT_GT(totals[3], 5.0);
  // Steps: every change is a whole number of quarter EV.
  for (size_t k = 1; k < totals.size(); ++k) {
    const double ev = std::log2(totals[k] / totals[k - 1]) / 0.25;
    EXPECT_NEAR(ev, std::round(ev), 1e-9);
  }
  // Converged: linear target 0.4^2.2 = 0.133 from radiance 0.02 -> 6.6x of the reference 5 ms.
  const double want = 5.0 * std::pow(0.4, 2.2) / 0.02;
  EXPECT_NEAR(std::log2(totals.back() / want), 0.0, 0.2);
  // Exposure time saturates at its maximum before gain takes over.
  EXPECT_EQ(ae.Next().exposure_ms, 20.0);
  EXPECT_GT(ae.Next().gain, 1.0);
}

TEST(AutoExposure, DeadBandHoldsNearTheTarget) {
  AutoExposureOptions ao;
  ao.enabled = true;
  ao.lag_frames = 0;
  ao.speed = 1.0;
  ao.step_ev = 1.0 / 12.0;
  ao.target = 0.4;
  // 10 % brighter than the target (linear response): 0.135 EV too much.
  const cv::Mat frame(16, 16, CV_8U, cv::Scalar(112));
  ResponseCurve linear;
  linear.type = "linear";
  for (double band : {0.0, 0.1, 0.2}) {
    ao.dead_band_ev = band;
    AutoExposure ae(ao, {5.0, 1.0}, linear);
    ae.Observe(frame);
    const double change_ev = std::log2(ae.Next().exposure_ms / 5.0);
    if (band < 0.137) {
      EXPECT_NEAR(change_ev, -2.0 / 12.0, 1e-9) << band;  // two steps, rounded from 0.137 EV
    } else {
      EXPECT_NEAR(change_ev, 0.0, 1e-12) << band;
    }
  }
}

TEST(AutoExposure, DisabledKeepsTheInitialSetting) {
  AutoExposureOptions ao;
  AutoExposure ae(ao, {3.0, 2.0}, ResponseCurve{});
  ae.Observe(cv::Mat(8, 8, CV_8U, cv::Scalar(250)));
  EXPECT_EQ(ae.Next().exposure_ms, 3.0);
  EXPECT_EQ(ae.Next().gain, 2.0);
}

}  // namespace
}  // namespace abslam::sim
