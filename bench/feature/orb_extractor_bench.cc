// ORB extraction time per frame: our extractor and OpenCV's ORB for scale, on the real KITTI
// clip (1226x370, 2000 features) and on a 640x480 crop-and-resize of it (1000 features).
// Run: build-x/bench/feature/bench_feature  (one core: taskset -c 0 ...)
#include <benchmark/benchmark.h>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "slam/feature/orb_extractor.h"

namespace {

const char* kKittiFrame =
    ABSLAM_SOURCE_DIR "/../shared/data/real/kitti-07-first160/image_0/000050.png";

cv::Mat KittiFrame() {
  cv::Mat image = cv::imread(kKittiFrame, cv::IMREAD_GRAYSCALE);
  if (image.empty()) image = cv::Mat(370, 1226, CV_8UC1, cv::Scalar(0));
  return image;
}

// 640x480 from the central 490x370 of the KITTI frame, upscaled (real texture, VGA size).
cv::Mat VgaFrame() {
  const cv::Mat kitti = KittiFrame();
  cv::Mat vga;
  cv::resize(kitti(cv::Rect((kitti.cols - 493) / 2, 0, 493, 370)), vga, cv::Size(640, 480));
  return vga;
}

void BM_OrbExtractor(benchmark::State& state, cv::Mat image, int n_features) {
  abslam::OrbExtractorOptions options;
  options.n_features = n_features;
  abslam::OrbExtractor extractor(options);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  for (auto _ : state) {
    extractor.Extract(image, &keypoints, &descriptors);
    benchmark::DoNotOptimize(descriptors.data);
  }
  state.counters["keypoints"] = static_cast<double>(keypoints.size());
}

void BM_OpenCvOrb(benchmark::State& state, cv::Mat image, int n_features) {
  auto orb = cv::ORB::create(n_features, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  for (auto _ : state) {
    orb->detectAndCompute(image, cv::noArray(), keypoints, descriptors);
    benchmark::DoNotOptimize(descriptors.data);
  }
  state.counters["keypoints"] = static_cast<double>(keypoints.size());
}

BENCHMARK_CAPTURE(BM_OrbExtractor, vga_1000, VgaFrame(), 1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OrbExtractor, kitti_2000, KittiFrame(), 2000)->Unit(benchmark::kMillisecond);
// The initialisation extractor runs with 5x the features (ORB-SLAM3 monocular).
BENCHMARK_CAPTURE(BM_OrbExtractor, vga_5000_init, VgaFrame(), 5000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OrbExtractor, kitti_10000_init, KittiFrame(), 10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OpenCvOrb, vga_1000, VgaFrame(), 1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OpenCvOrb, kitti_2000, KittiFrame(), 2000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
