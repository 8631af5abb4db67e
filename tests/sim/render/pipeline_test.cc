// Pipelined exposures (SceneRenderer::SubmitExposure / RetrieveExposure, two render lanes) give
// the same bytes as one RenderExposure after the other, auto exposure and blur included.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "render_test_util.h"

namespace abslam::sim {
namespace {

void ExpectPipelinedEqualsSequential(const std::string& time_of_day, int subframes) {
  const RoadGeometry road = testing::StraightRoad();
  RendererOptions o = testing::Options("town");
  o.time_of_day = time_of_day;  // night: auto exposure, the gain follows the frames before
  o.seed = 3;
  const int frames = 7;
  std::vector<cv::Mat> sequential, pipelined;
  {
    SceneRenderer renderer(o, road);
    for (int k = 0; k < frames; ++k) {
      sequential.push_back(
          renderer.RenderExposure(testing::Exposure(10.0 + 3.0 * k, subframes), k));
    }
  }
  SceneRenderer renderer(o, road);
  for (int k = 0; k < frames; ++k) {
    renderer.SubmitExposure(testing::Exposure(10.0 + 3.0 * k, subframes), k);
    if (renderer.exposures_in_flight() == SceneRenderer::kMaxInFlight) {
      pipelined.push_back(renderer.RetrieveExposure());
    }
  }
  while (renderer.exposures_in_flight() > 0) pipelined.push_back(renderer.RetrieveExposure());
  ASSERT_EQ(pipelined.size(), sequential.size());
  for (int k = 0; k < frames; ++k) {
    ASSERT_EQ(pipelined[k].size(), sequential[k].size());
    EXPECT_EQ(cv::norm(pipelined[k], sequential[k], cv::NORM_INF), 0.0) << "frame " << k;
  }
  // A synchronous call with frames in flight is refused, not silently reordered.
  renderer.SubmitExposure(testing::Exposure(10.0, 1), 0);
  EXPECT_ANY_THROW(renderer.RenderExposure(testing::Exposure(10.0, 1), 0));
  renderer.RetrieveExposure();
}

TEST(Pipeline, DayFramesEqualSequentialOnes) { ExpectPipelinedEqualsSequential("day", 1); }
TEST(Pipeline, NightAutoExposureAndBlurEqualSequentialOnes) {
  ExpectPipelinedEqualsSequential("night", 8);
}

}  // namespace
}  // namespace abslam::sim
