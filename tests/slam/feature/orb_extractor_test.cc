#include "slam/feature/orb_extractor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "slam/map/descriptor.h"
#include "slam/util/error.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {

// Deterministic texture: random rectangles and discs of random grey, lightly blurred.
cv::Mat TexturedImage(int width, int height, unsigned seed) {
  cv::Mat image(height, width, CV_8UC1, cv::Scalar(128));
  std::mt19937 rng(seed);
  auto uniform = [&](int lo, int hi) { return lo + static_cast<int>(rng() % (hi - lo + 1)); };
  const int n_shapes = width * height / 250;
  for (int i = 0; i < n_shapes; ++i) {
    // Draws in a fixed order: the order in which a call's arguments are evaluated is
    // unspecified (g++ goes right to left, clang left to right), and the image must not depend
    // on the compiler. This is g++'s order, so the image is the one the thresholds were set on.
    const int cy = uniform(0, height - 1);
    const int cx = uniform(0, width - 1);
    const cv::Point c(cx, cy);
    const cv::Scalar grey(uniform(0, 255));
    if (i % 2 == 0) {
      const int h = uniform(3, 25);
      const int w = uniform(3, 25);
      cv::rectangle(image, c, c + cv::Point(w, h), grey, cv::FILLED);
    } else {
      cv::circle(image, c, uniform(2, 12), grey, cv::FILLED);
    }
  }
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

struct Extraction {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Extraction Extract(const cv::Mat& image, int n_features = 1000) {
  OrbExtractorOptions options;
  options.n_features = n_features;
  OrbExtractor extractor(options);
  Extraction e;
  extractor.Extract(image, &e.keypoints, &e.descriptors);
  return e;
}

// Index of the keypoint of `octave` nearest `p` (level-0 pixels) within `radius`, or -1.
int FindNear(const std::vector<cv::KeyPoint>& kps, cv::Point2f p, int octave, float radius) {
  int best = -1;
  float best_d = radius;
  for (size_t i = 0; i < kps.size(); ++i) {
    if (kps[i].octave != octave) continue;
    const float d = std::hypot(kps[i].pt.x - p.x, kps[i].pt.y - p.y);
    if (d <= best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(OrbExtractor, FeaturesPerLevelFollowTheGeometricSeries) {
  OrbExtractor extractor(OrbExtractorOptions{});
  EXPECT_EQ(extractor.FeaturesPerLevel(), (std::vector<int>{217, 181, 151, 126, 105, 87, 73, 60}));
  OrbExtractorOptions init;
  init.n_features = 5000;
  EXPECT_EQ(OrbExtractor(init).FeaturesPerLevel(),
            (std::vector<int>{1086, 905, 754, 628, 524, 436, 364, 303}));
  ASSERT_EQ(extractor.ScaleFactors().size(), 8u);
  EXPECT_NEAR(extractor.ScaleFactors()[7], 3.5832, 1e-4);
  EXPECT_NEAR(extractor.LevelSigma2()[2], 1.44 * 1.44, 1e-5);
  EXPECT_NEAR(extractor.InvLevelSigma2()[1], 1.0 / 1.44, 1e-6);
}

TEST(OrbExtractor, OptionsCheckNamesTheField) {
  OrbExtractorOptions bad;
  bad.scale_factor = 1.0;
  try {
    bad.Check();
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scale_factor"), std::string::npos);
  }
}

TEST(OrbExtractor, PyramidSizesAndKeypointFields) {
  const cv::Mat image = TexturedImage(640, 480, 1);
  OrbExtractor extractor(OrbExtractorOptions{});
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  extractor.Extract(image, &kps, &desc);
  const auto& pyr = extractor.Pyramid();
  ASSERT_EQ(pyr.size(), 8u);
  const int widths[] = {640, 533, 444, 370, 309, 257, 214, 179};
  const int heights[] = {480, 400, 333, 278, 231, 193, 161, 134};
  for (int l = 0; l < 8; ++l) {
    EXPECT_EQ(pyr[l].cols, widths[l]);
    EXPECT_EQ(pyr[l].rows, heights[l]);
  }
  ASSERT_EQ(desc.rows, static_cast<int>(kps.size()));
  EXPECT_EQ(desc.cols, 32);
  EXPECT_EQ(desc.type(), CV_8U);
  std::vector<int> per_level(8, 0);
  for (const cv::KeyPoint& kp : kps) {
    ASSERT_GE(kp.octave, 0);
    ASSERT_LT(kp.octave, 8);
    ++per_level[kp.octave];
    EXPECT_FLOAT_EQ(kp.size, 31.0f * extractor.ScaleFactors()[kp.octave]);
    EXPECT_GE(kp.angle, 0.0f);
    EXPECT_LT(kp.angle, 360.0f);
    EXPECT_GE(kp.pt.x, 18.0f);
    EXPECT_LE(kp.pt.x, 640 - 18.0f);
    EXPECT_GE(kp.pt.y, 18.0f);
    EXPECT_LE(kp.pt.y, 480 - 18.0f);
    EXPECT_GT(kp.response, 0.0f);
  }
  for (int l = 0; l < 8; ++l) {
    EXPECT_NEAR(per_level[l], extractor.FeaturesPerLevel()[l], 4) << "level " << l;
  }
  // Level 7 is 179x134: its pixel (0, 0) covers input pixels [0, 640/179) x [0, 480/134).
  const cv::Point2f corner = extractor.LevelToInput({-0.5f, -0.5f}, 7);
  EXPECT_FLOAT_EQ(corner.x, -0.5f);
  EXPECT_FLOAT_EQ(corner.y, -0.5f);
  const cv::Point2f p = extractor.LevelToInput({10.0f, 20.0f}, 7);
  EXPECT_NEAR(p.x, 10.5 * 640.0 / 179.0 - 0.5, 1e-4);
  EXPECT_NEAR(p.y, 20.5 * 480.0 / 134.0 - 0.5, 1e-4);
  const cv::Point2f back = extractor.InputToLevel(p, 7);
  EXPECT_NEAR(back.x, 10.0f, 1e-4);
  EXPECT_NEAR(back.y, 20.0f, 1e-4);
}

TEST(OrbExtractor, CountCloseToTarget) {
  for (int n : {1000, 2000}) {
    const Extraction e = Extract(TexturedImage(1226, 370, 2), n);
    EXPECT_GE(static_cast<int>(e.keypoints.size()), n * 97 / 100) << n;
    EXPECT_LE(static_cast<int>(e.keypoints.size()), n + 3 * 8) << n;
  }
}

TEST(OrbExtractor, SpreadCoversEveryCellOfA4x4Grid) {
  const Extraction e = Extract(TexturedImage(640, 480, 3));
  int count[4][4] = {};
  for (const cv::KeyPoint& kp : e.keypoints) {
    ++count[std::min(3, static_cast<int>(kp.pt.y / 120))]
           [std::min(3, static_cast<int>(kp.pt.x / 160))];
  }
  const double mean = e.keypoints.size() / 16.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      // Border cells lose the 19-px margin; still every cell holds at least half the mean.
      EXPECT_GE(count[i][j], 0.5 * mean) << "cell " << i << "," << j;
      EXPECT_LE(count[i][j], 1.6 * mean) << "cell " << i << "," << j;
    }
  }
}

TEST(OrbExtractor, SpreadOnAnImageWithOneTexturedCornerStillReachesTheFlatPart) {
  // Strong texture in the top-left quarter, weak (low-contrast) texture elsewhere: the per-cell
  // fallback threshold must find corners in the weak part.
  cv::Mat weak = TexturedImage(640, 480, 4);
  weak.convertTo(weak, CV_8U, 0.08, 110);  // contrast ~20 grey levels: below threshold 20
  TexturedImage(320, 240, 5).copyTo(weak(cv::Rect(0, 0, 320, 240)));
  const Extraction e = Extract(weak);
  int in_weak = 0;
  for (const cv::KeyPoint& kp : e.keypoints) {
    if (kp.pt.x > 340 || kp.pt.y > 260) ++in_weak;
  }
  EXPECT_GT(in_weak, 300);
}

TEST(OrbExtractor, AngleRotatesWithTheImage) {
  const cv::Mat image = TexturedImage(640, 480, 6);
  cv::Mat rotated;
  cv::rotate(image, rotated, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H - 1 - y, x)
  const Extraction a = Extract(image), b = Extract(rotated);
  std::vector<double> diffs;
  for (const cv::KeyPoint& kp : a.keypoints) {
    const cv::Point2f p(image.rows - 1 - kp.pt.y, kp.pt.x);
    const int j = FindNear(b.keypoints, p, kp.octave, 0.5f);
    if (j < 0) continue;
    double d = b.keypoints[j].angle - kp.angle - 90.0;
    d = std::remainder(d, 360.0);
    diffs.push_back(std::abs(d));
  }
  ASSERT_GT(diffs.size(), 300u);
  EXPECT_LT(Median(diffs), 1.0);
  const double within = std::count_if(diffs.begin(), diffs.end(), [](double d) { return d < 5; });
  EXPECT_GT(within / diffs.size(), 0.9);
}

TEST(OrbExtractor, DescriptorsOfAShiftedImageMatch) {
  const cv::Mat big = TexturedImage(660, 500, 7);
  const cv::Mat a = big(cv::Rect(0, 0, 640, 480)).clone();
  const cv::Mat b = big(cv::Rect(7, 4, 640, 480)).clone();
  const Extraction ea = Extract(a), eb = Extract(b);
  std::vector<double> same, level0, other;
  for (size_t i = 0; i < eb.keypoints.size(); ++i) {
    const cv::KeyPoint& kp = eb.keypoints[i];
    const int j = FindNear(ea.keypoints, kp.pt + cv::Point2f(7, 4), kp.octave, 1.0f);
    if (j < 0) continue;
    const double d = DescriptorDistance(eb.descriptors.row(i), ea.descriptors.row(j));
    same.push_back(d);
    if (kp.octave == 0) level0.push_back(d);
    const int k = (j + 97) % ea.keypoints.size();  // an unrelated keypoint
    other.push_back(DescriptorDistance(eb.descriptors.row(i), ea.descriptors.row(k)));
  }
  ASSERT_GT(same.size(), 300u);
  ASSERT_GT(level0.size(), 100u);
  EXPECT_EQ(Median(level0), 0.0);  // an integer shift is exact at level 0
  EXPECT_LT(Median(same), 15.0);
  EXPECT_GT(Median(other), 90.0);  // and unrelated pairs are far apart
}

TEST(OrbExtractor, Deterministic) {
  const cv::Mat image = TexturedImage(752, 480, 8);
  const Extraction a = Extract(image), b = Extract(image);
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    EXPECT_EQ(a.keypoints[i].pt, b.keypoints[i].pt);
    EXPECT_EQ(a.keypoints[i].angle, b.keypoints[i].angle);
    EXPECT_EQ(a.keypoints[i].octave, b.keypoints[i].octave);
  }
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING), 0.0);
  // One extractor reused over frames gives the same as a fresh one.
  OrbExtractor reused(OrbExtractorOptions{});
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  reused.Extract(TexturedImage(640, 480, 9), &kps, &desc);
  reused.Extract(image, &kps, &desc);
  ASSERT_EQ(kps.size(), a.keypoints.size());
  EXPECT_EQ(cv::norm(desc, a.descriptors, cv::NORM_HAMMING), 0.0);
}

TEST(OrbExtractor, FlatTinyAndWrongInputs) {
  EXPECT_TRUE(Extract(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))).keypoints.empty());
  EXPECT_TRUE(Extract(cv::Mat(480, 640, CV_8UC1, cv::Scalar(255))).keypoints.empty());
  EXPECT_TRUE(Extract(TexturedImage(30, 20, 1)).keypoints.empty());
  EXPECT_TRUE(Extract(cv::Mat()).keypoints.empty());
  OrbExtractor extractor(OrbExtractorOptions{});
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  EXPECT_THROW(extractor.Extract(cv::Mat(48, 64, CV_8UC3), &kps, &desc), InputError);
}

// Consecutive frames of the real KITTI clip: ratio-test matches that survive an F-RANSAC.
// Measured 785 / 382 / 372 inliers at frames 0 / 50 / 100 (OpenCV's ORB descriptors on the
// same keypoints: 834 / 382 / 291), so the generated pattern is as discriminative.
TEST(OrbExtractor, RealKittiFramesMatch) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const std::string dir = (testing_data::KittiClip() / "image_0").string() + "/";
  OrbExtractorOptions options;
  options.n_features = 2000;
  OrbExtractor extractor(options);
  for (int frame : {0, 50, 100}) {
    const cv::Mat a = cv::imread(dir + cv::format("%06d.png", frame), cv::IMREAD_GRAYSCALE);
    const cv::Mat b = cv::imread(dir + cv::format("%06d.png", frame + 1), cv::IMREAD_GRAYSCALE);
    Extraction ea, eb;
    extractor.Extract(a, &ea.keypoints, &ea.descriptors);
    extractor.Extract(b, &eb.keypoints, &eb.descriptors);
    EXPECT_GE(ea.keypoints.size(), 1950u);
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_HAMMING).knnMatch(ea.descriptors, eb.descriptors, knn, 2);
    std::vector<cv::Point2f> pa, pb;
    for (const auto& m : knn) {
      if (m.size() == 2 && m[0].distance < 0.7f * m[1].distance && m[0].distance < 50) {
        pa.push_back(ea.keypoints[m[0].queryIdx].pt);
        pb.push_back(eb.keypoints[m[0].trainIdx].pt);
      }
    }
    ASSERT_GE(pa.size(), 8u);
    cv::Mat inliers;
    cv::findFundamentalMat(pa, pb, cv::FM_RANSAC, 1.0, 0.999, inliers);
    EXPECT_GE(cv::countNonZero(inliers), 300) << "frame " << frame;
  }
}

TEST(DescriptorDistance, ExactPopcount) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    uint8_t a[32], b[32];
    int expected = 0;
    for (int i = 0; i < 32; ++i) {
      a[i] = static_cast<uint8_t>(rng());
      b[i] = static_cast<uint8_t>(trial == 0 ? a[i] : rng());
      expected += static_cast<int>(std::bitset<8>(a[i] ^ b[i]).count());
    }
    ASSERT_EQ(DescriptorDistance(a, b), expected);
    ASSERT_EQ(HammingDistance256(a, b), expected);  // the matchers' copy of the same count
  }
  uint8_t zeros[32] = {}, ones[32];
  std::fill(ones, ones + 32, 0xFF);
  EXPECT_EQ(DescriptorDistance(zeros, ones), 256);
  cv::Mat ma(1, 32, CV_8U, zeros), mb(1, 32, CV_8U, ones);
  EXPECT_EQ(DescriptorDistance(ma, mb), 256);
}

}  // namespace
}  // namespace abslam
