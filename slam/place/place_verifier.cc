// Ratio-test matching and fundamental-matrix RANSAC for a place candidate (place_verifier.h).
#include "slam/place/place_verifier.h"

#include <opencv2/calib3d.hpp>

#include "slam/map/descriptor.h"
#include "slam/util/error.h"

namespace abslam::place {

void PlaceVerifierOptions::Check() const {
  Require(max_distance >= 0 && max_distance <= 256, "place verifier: max_distance in [0, 256]");
  Require(ratio > 0 && ratio <= 1, "place verifier: ratio in (0, 1]");
  Require(ransac_px > 0 && confidence > 0 && confidence < 1,
          "place verifier: ransac_px > 0 and confidence in (0, 1)");
  Require(min_inliers >= 8, "place verifier: min_inliers >= 8");
}

PlaceVerification VerifyPlace(const std::vector<cv::KeyPoint>& query_keypoints,
                              const cv::Mat& query_descriptors,
                              const std::vector<cv::KeyPoint>& place_keypoints,
                              const cv::Mat& place_descriptors, const PlaceVerifierOptions& options,
                              const std::vector<bool>* query_mask) {
  options.Check();
  Require(int(query_keypoints.size()) == query_descriptors.rows &&
              int(place_keypoints.size()) == place_descriptors.rows,
          "place verifier: one descriptor row per keypoint");
  Require(place_descriptors.empty() ||
              (place_descriptors.type() == CV_8UC1 && place_descriptors.cols == 32),
          "place verifier: descriptors must be N x 32 CV_8U (256-bit ORB)");
  PlaceVerification out;
  std::vector<cv::Point2f> a, b;
  Require(!query_mask || int(query_mask->size()) == query_descriptors.rows,
          "place verifier: one mask entry per query descriptor");
  // The place's rows back to back, as the scan reads them (a view when they are already).
  const cv::Mat place_rows =
      place_descriptors.isContinuous() ? place_descriptors : place_descriptors.clone();
  for (int i = 0; i < query_descriptors.rows; ++i) {
    if (query_mask && !(*query_mask)[i]) continue;
    const BestTwoDistances nn =
        NearestTwo(query_descriptors.ptr<uint8_t>(i), place_rows.ptr<uint8_t>(), place_rows.rows);
    if (!nn.Passes(options.max_distance, options.ratio)) continue;
    const int best_j = nn.index;
    a.push_back(query_keypoints[i].pt);
    b.push_back(place_keypoints[best_j].pt);
  }
  out.matches = static_cast<int>(a.size());
  if (out.matches < 8) return out;
  std::vector<uchar> mask;
  const cv::Mat f =
      cv::findFundamentalMat(a, b, cv::FM_RANSAC, options.ransac_px, options.confidence, mask);
  if (f.empty()) return out;
  for (const uchar m : mask) out.inliers += m != 0;
  out.accepted = out.inliers >= options.min_inliers;
  return out;
}

}  // namespace abslam::place
