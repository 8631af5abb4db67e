// Place recognition on rendered town frames: keyframes every 4 m along a 240 m route are
// indexed. A pass is three frames 2 m apart; it recognises a place when the index's best
// candidates pass the geometric check and the three matches are temporally consistent.
// Passes near indexed keyframes (0.3-1.2 m on, 0.4 m aside, 3 deg turned) must find a keyframe
// within 4 m (recall); passes over a stretch of the route never indexed must find none
// (precision).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "sim/render/scene_renderer.h"
#include "sim/render/synthetic_road.h"
#include "slam/feature/orb_extractor.h"
#include "slam/place/place_index.h"
#include "slam/place/place_verifier.h"
#include "slam/place/temporal_consistency.h"

namespace abslam::place {
namespace {

using sim::CenterlineSample;
using sim::RoadGeometry;

constexpr double kSpacing = 4.0;

RoadGeometry Route() {
  return sim::MakeSyntheticRoad(
      {{-30.0, 0.0}, {120.0, 0.0}, {200.0, 50.0}, {230.0, 130.0}, {200.0, 260.0}, {100.0, 300.0}});
}

// Camera in the right lane, `aside` m further left, 1.6 m up, looking along the route.
Rigid3d PoseAt(const RoadGeometry& road, double s_m, double aside, double yaw_deg) {
  const CenterlineSample* best = &road.centerline.front();
  for (const CenterlineSample& c : road.centerline) {
    if (std::abs(c.s_m - s_m) < std::abs(best->s_m - s_m)) best = &c;
  }
  const Eigen::Vector3d left(-best->tangent.y(), best->tangent.x(), 0.0);
  const Eigen::Vector3d p = best->position + (aside - 1.75) * left;
  const double yaw = std::atan2(best->tangent.y(), best->tangent.x()) * 180 / M_PI + yaw_deg;
  Eigen::Matrix3d world_from_level;
  world_from_level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(yaw * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      world_from_level *
      Eigen::AngleAxisd(5.0 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Rigid3d(r, Eigen::Vector3d(p.x(), p.y(), 1.6));
}

struct View {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

TEST(PlaceRendered, RecallOnRevisitsPrecisionOnNewPlaces) {
  sim::RendererOptions o;
  o.camera = PinholeCamera::FromHfov(640, 480, 90.0);
  o.scenes_root = ABSLAM_SOURCE_DIR "/scenes";
  o.scene = "town";
  const RoadGeometry road = Route();
  sim::SceneRenderer renderer(o, road);
  OrbExtractor orb(OrbExtractorOptions{});
  auto describe = [&](double s, double aside, double yaw, int64_t index) {
    const cv::Mat img = renderer.RenderExposure({PoseAt(road, s, aside, yaw)}, index);
    if (const char* dump = std::getenv("ABSLAM_PLACE_TEST_DUMP")) {
      cv::imwrite(std::string(dump) + "/place_" + std::to_string(int(s * 10)) + ".png", img);
    }
    View v;
    orb.Extract(img, &v.keypoints, &v.descriptors);
    return v;
  };
  PlaceIndex index;
  std::vector<View> keyframes;
  for (double s = 0; s <= 240.0; s += kSpacing) {
    keyframes.push_back(describe(s, 0.0, 0.0, int64_t(keyframes.size())));
    index.Add({0, uint64_t(keyframes.size() - 1)}, keyframes.back().descriptors);
  }
  // The best verified keyframe among the index's three best candidates, or -1.
  auto recognise = [&](const View& q, PlaceVerification* v) {
    std::vector<int> matched;
    const auto candidates = index.Query(q.descriptors, 3, 1, {}, &matched);
    const std::vector<bool> mask = DistinctiveMask(matched, index.stats().places);
    for (const PlaceCandidate& c : candidates) {
      const View& kf = keyframes[c.id.keyframe];
      *v = VerifyPlace(q.keypoints, q.descriptors, kf.keypoints, kf.descriptors, {}, &mask);
      if (v->accepted) return int(c.id.keyframe);
    }
    return -1;
  };
  // A pass of three frames 2 m apart from s_m: accepted when the three verified matches are
  // temporally consistent. Returns the last matched keyframe, or -1.
  auto pass = [&](double s_m, double aside, double yaw, int64_t index) {
    TemporalConsistency chain;
    PlaceVerification v;
    for (int k = 0; k < 3; ++k) {
      const int kf = recognise(describe(s_m + 2.0 * k, aside, yaw, index + k), &v);
      std::optional<PlaceId> match;
      if (kf >= 0) match = PlaceId{0, uint64_t(kf)};
      if (chain.Add(match)) return kf;
    }
    return -1;
  };
  int found = 0, revisits = 0;
  for (double s = 10.0; s <= 220.0; s += 30.0, ++revisits) {
    const double offset = 0.3 + 0.9 * ((revisits * 7) % 10) / 10.0;
    const double last_s = s + offset + 4.0;
    const int kf = pass(s + offset, 0.4, 3.0, 1000 + 10 * revisits);
    const bool hit = kf >= 0 && std::abs(kf * kSpacing - last_s) <= kSpacing;
    EXPECT_TRUE(hit) << "revisit at s = " << last_s << " gave keyframe " << kf;
    found += hit;
  }
  EXPECT_EQ(found, revisits);
  for (double s = 300.0; s <= 400.0; s += 12.5) {
    EXPECT_EQ(pass(s, 0.0, 0.0, 2000 + int(s)), -1) << "new place at s = " << s;
  }
}

}  // namespace
}  // namespace abslam::place
