// Photometric chain: each stage against its own formula.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <sstream>

#include "sim/sensors/photometric_chain.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

PhotometricOptions Plain() {
  PhotometricOptions o;
  o.response.type = "linear";
  o.full_well_electrons = 10000;
  o.shot_noise = false;
  return o;
}

double Mean(const cv::Mat& m) { return cv::mean(m)[0]; }
double Std(const cv::Mat& m) {
  cv::Scalar mean, sd;
  cv::meanStdDev(m, mean, sd);
  return sd[0];
}

TEST(PhotometricChain, VignettingIsTheRadialPolynomial) {
  PhotometricOptions o = Plain();
  o.vignetting = {-0.3, 0.05, -0.01};
  const PhotometricChain chain(o, 101, 61, 50.0, 30.0);
  EXPECT_NEAR(chain.Vignetting(50, 30), 1.0, 1e-6);
  // Corner pixel (0, 0): r^2 = (50^2 + 30^2) / (50.5^2 + 30.5^2).
  const double r2 = (50.0 * 50 + 30.0 * 30) / (50.5 * 50.5 + 30.5 * 30.5);
  EXPECT_NEAR(chain.Vignetting(0, 0), 1 + r2 * (-0.3 + r2 * (0.05 - 0.01 * r2)), 1e-6);
  const cv::Mat flat(61, 101, CV_32F, cv::Scalar(0.5f));
  const cv::Mat img = chain.Apply(flat, {5.0, 1.0}, 0, 0);
  EXPECT_NEAR(img.at<uint8_t>(30, 50), 128, 1);
  EXPECT_NEAR(img.at<uint8_t>(0, 0), 127.5 * chain.Vignetting(0, 0), 1);
}

TEST(PhotometricChain, LensBlurSpreadsAPointAndKeepsItsEnergy) {
  PhotometricOptions o = Plain();
  o.psf_sigma_px = 1.0;
  const PhotometricChain chain(o, 41, 41, 20.0, 20.0);
  cv::Mat point(41, 41, CV_32F, cv::Scalar(0.f));
  point.at<float>(20, 20) = 0.9f;
  const cv::Mat img = chain.Apply(point, {5.0, 1.0}, 0, 0);
  // Gaussian of sigma 1: the centre keeps 1 / (2 pi) of the energy, a neighbour e^-0.5 of that.
  EXPECT_NEAR(img.at<uint8_t>(20, 20), 0.9 * 255 / (2 * M_PI), 1.5);
  EXPECT_NEAR(img.at<uint8_t>(20, 21), 0.9 * 255 / (2 * M_PI) * std::exp(-0.5), 1.5);
  EXPECT_NEAR(cv::sum(img)[0], 0.9 * 255, 6.0);
}

TEST(PhotometricChain, ExposureTimesGainScalesTheSignal) {
  const PhotometricChain chain(Plain(), 64, 64, 31.5, 31.5);
  const cv::Mat flat(64, 64, CV_32F, cv::Scalar(0.2f));
  EXPECT_NEAR(Mean(chain.Apply(flat, {5.0, 1.0}, 0, 0)), 51.0, 0.6);
  EXPECT_NEAR(Mean(chain.Apply(flat, {10.0, 1.0}, 0, 0)), 102.0, 0.6);
  EXPECT_NEAR(Mean(chain.Apply(flat, {5.0, 3.0}, 0, 0)), 153.0, 0.6);
}

TEST(PhotometricChain, ShotAndReadNoiseFollowThePhotonCount) {
  PhotometricOptions o = Plain();
  o.full_well_electrons = 2000;
  o.shot_noise = true;
  o.read_noise_electrons = 10;
  const PhotometricChain chain(o, 256, 256, 127.5, 127.5);
  for (float level : {0.1f, 0.4f, 0.8f}) {
    const cv::Mat flat(256, 256, CV_32F, cv::Scalar(level));
    const double mu = level * 2000.0;
    const double expected = std::sqrt(mu + 100.0) / 2000.0 * 255.0;  // grey levels
    const double measured = Std(chain.Apply(flat, {5.0, 1.0}, 3, 7));
    EXPECT_NEAR(measured, std::sqrt(expected * expected + 1.0 / 12.0), 0.05 * expected)
        << "level " << level;
  }
}

TEST(PhotometricChain, FixedPatternStaysAcrossFramesAndFollowsTheCamera) {
  PhotometricOptions o = Plain();
  o.prnu = 0.02;
  o.dsnu_electrons = 20;
  o.camera_seed = 11;
  const PhotometricChain a(o, 64, 32, 31.5, 15.5), b(o, 64, 32, 31.5, 15.5);
  o.camera_seed = 12;
  const PhotometricChain c(o, 64, 32, 31.5, 15.5);
  double sg = 0, so = 0, diff = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      EXPECT_EQ(a.PixelGain(x, y), b.PixelGain(x, y));
      sg += (a.PixelGain(x, y) - 1) * (a.PixelGain(x, y) - 1);
      so += a.PixelOffset(x, y) * a.PixelOffset(x, y);
      diff += std::abs(a.PixelGain(x, y) - c.PixelGain(x, y));
    }
  EXPECT_NEAR(std::sqrt(sg / 2048), 0.02, 0.003);
  EXPECT_NEAR(std::sqrt(so / 2048), 20.0, 3.0);
  EXPECT_GT(diff / 2048, 0.01);
  // Without temporal noise a frame shows the pattern: two frames are identical.
  const cv::Mat flat(32, 64, CV_32F, cv::Scalar(0.5f));
  EXPECT_EQ(cv::norm(a.Apply(flat, {5, 1}, 0, 0), a.Apply(flat, {5, 1}, 9, 0), cv::NORM_INF), 0);
  EXPECT_GT(Std(a.Apply(flat, {5, 1}, 0, 0)), 2.0);
}

TEST(PhotometricChain, ResponseCurveAndQuantisation) {
  PhotometricOptions o = Plain();
  o.response.type = "gamma";
  o.response.gamma = 2.2;
  const PhotometricChain chain(o, 8, 8, 3.5, 3.5);
  EXPECT_EQ(chain.Quantise(0.5), std::lround(255 * std::pow(0.5, 1 / 2.2)));
  EXPECT_EQ(chain.Quantise(1.7), 255);
  EXPECT_EQ(chain.Quantise(-1.0), 0);
  EXPECT_NEAR(o.response.Inverse(o.response.Apply(0.3)), 0.3, 1e-9);
  o.response.type = "points";
  o.response.points = {{0, 0}, {0.5, 0.7}, {0.6, 0.65}, {1, 1}};
  try {
    o.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.response.points"), std::string::npos);
  }
  o.response.points = {{0, 0}, {0.5, 0.7}, {1, 1}};
  EXPECT_NO_THROW(o.Check());
  EXPECT_NEAR(o.response.Apply(0.25), 0.35, 1e-12);
}

TEST(PhotometricChain, JpegKeepsTheMeanAndChangesThePixels) {
  PhotometricOptions o = Plain();
  o.read_noise_electrons = 40;
  const PhotometricChain raw(o, 128, 96, 63.5, 47.5);
  o.jpeg_quality = 60;
  const PhotometricChain jpeg(o, 128, 96, 63.5, 47.5);
  cv::Mat ramp(96, 128, CV_32F);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 128; ++x) ramp.at<float>(y, x) = 0.1f + 0.6f * x / 127.f;
  const cv::Mat a = raw.Apply(ramp, {5, 1}, 0, 1), b = jpeg.Apply(ramp, {5, 1}, 0, 1);
  EXPECT_NEAR(Mean(a), Mean(b), 1.0);
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1) / a.total(), 0.5);
  EXPECT_LT(Std(b - a + 128), Std(a - a + 128) + 20);  // a smoothing, not a different image
}

// The exposure pass (four pixels at a time, then a scalar tail) against the chain's formula
// evaluated pixel by pixel in double precision, on a width that is not a multiple of 4: within
// one grey level everywhere (float against double), equal in nearly every pixel.
TEST(PhotometricChain, ExposePassIsThePerPixelFormula) {
  PhotometricOptions o;
  o.full_well_electrons = 5000;
  o.read_noise_electrons = 4.0;
  o.prnu = 0.01;
  o.dsnu_electrons = 3.0;
  o.vignetting = {-0.3, 0.0, 0.0};
  o.response.gamma = 1.8;
  const int w = 67, h = 9;
  const PhotometricChain chain(o, w, h, 33.0, 4.0);
  cv::Mat radiance(h, w, CV_32F);
  cv::randu(radiance, -0.05f, 1.2f);  // below 0 and beyond full well too
  const ExposureSetting e{7.0, 1.5};
  cv::Mat out;
  chain.Expose(radiance, e, 3, 11, &out);
  const std::vector<float>& g = GaussianTable();
  int equal = 0;
  for (int y = 0; y < h; ++y) {
    const size_t a = NoiseRowStart(11, 3, y, 0, w), b = NoiseRowStart(11, 3, y, 1, w);
    for (int x = 0; x < w; ++x) {
      const double mu = std::max(0.0, double(radiance.at<float>(y, x))) * chain.Vignetting(x, y) *
                        o.full_well_electrons * e.exposure_ms / o.reference_exposure_ms;
      double n = mu + std::sqrt(mu) * g[a + size_t(x)] + o.read_noise_electrons * g[b + size_t(x)];
      n = n * chain.PixelGain(x, y) + chain.PixelOffset(x, y);
      const int want = chain.Quantise(n * e.gain / o.full_well_electrons);
      const int got = out.at<uint8_t>(y, x);
      EXPECT_LE(std::abs(got - want), 1) << x << "," << y;
      equal += got == want;
    }
  }
  EXPECT_GE(equal, int(0.98 * w * h));
}

TEST(PhotometricChain, DeterministicAndFramesDiffer) {
  PhotometricOptions o = Plain();
  o.read_noise_electrons = 20;
  const PhotometricChain chain(o, 64, 48, 31.5, 23.5);
  const cv::Mat flat(48, 64, CV_32F, cv::Scalar(0.3f));
  EXPECT_EQ(
      cv::norm(chain.Apply(flat, {5, 1}, 4, 2), chain.Apply(flat, {5, 1}, 4, 2), cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(chain.Apply(flat, {5, 1}, 4, 2), chain.Apply(flat, {5, 1}, 5, 2), cv::NORM_L1),
            1000);
}

TEST(PhotometricChain, PcalibIsTheInverseResponse) {
  PhotometricOptions o = Plain();
  o.response.type = "gamma";
  const PhotometricChain chain(o, 8, 8, 3.5, 3.5);
  std::istringstream in(chain.PcalibText());
  std::vector<double> g;
  for (double v; in >> v;) g.push_back(v);
  ASSERT_EQ(g.size(), 256u);
  EXPECT_NEAR(g[0], 0.0, 1e-6);
  EXPECT_NEAR(g[255], 255.0, 1e-6);
  EXPECT_NEAR(g[128], 255.0 * std::pow(128 / 255.0, 2.2), 1e-4);
  for (size_t i = 1; i < g.size(); ++i) EXPECT_GT(g[i], g[i - 1]);
}

}  // namespace
}  // namespace abslam::sim
