// Render worker processes (sim/render/render_process.h): the same bytes as the in-process render
// lanes, a dead worker named at the next read-back, and the fall-back to the lanes once this
// process has made an OSMesa context. Each TEST runs in a process of its own (ctest), so each
// starts able to fork.
#include "sim/render/render_process.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <opencv2/core.hpp>
#include <string>

#include "render_test_util.h"
#include "sim/render/appearance.h"
#include "sim/render/scene_renderer.h"

namespace abslam::sim {
namespace {

std::vector<cv::Mat> Pipelined(SceneRenderer& renderer, int frames, int subframes) {
  std::vector<cv::Mat> out;
  for (int k = 0; k < frames; ++k) {
    renderer.SubmitExposure(testing::Exposure(10.0 + 3.0 * k, subframes), k);
    if (renderer.exposures_in_flight() == SceneRenderer::kMaxInFlight) {
      out.push_back(renderer.RetrieveExposure());
    }
  }
  while (renderer.exposures_in_flight() > 0) out.push_back(renderer.RetrieveExposure());
  return out;
}

RendererOptions NightTown(int processes) {
  RendererOptions o = testing::Options("town");
  o.time_of_day = "night";  // auto exposure: metered first frame, gain from the frames before
  o.seed = 5;
  o.pipelined = true;
  o.render_processes = processes;
  return o;
}

// ctest runs each TEST in a fresh process; run in one process, the tests after the first find
// an OSMesa context made already.
#define REQUIRE_FORKABLE() \
  if (!RenderProcesses::CanFork()) GTEST_SKIP() << "run this test in a process of its own"

TEST(RenderProcesses, GiveTheBytesOfTheRenderLanes) {
  REQUIRE_FORKABLE();
  const RoadGeometry road = testing::StraightRoad();
  const int frames = 7, subframes = 8;
  std::vector<cv::Mat> from_processes;
  {
    SceneRenderer renderer(NightTown(2), road);  // first: no OSMesa context in this process yet
    ASSERT_EQ(renderer.render_processes(), 2);
    from_processes = Pipelined(renderer, frames, subframes);
    EXPECT_EQ(renderer.timings().exposures, frames);
    EXPECT_GT(renderer.render_processes_cpu_seconds(), 0.0);
  }
  SceneRenderer lanes(NightTown(0), road);
  ASSERT_EQ(lanes.render_processes(), 0);
  const std::vector<cv::Mat> from_lanes = Pipelined(lanes, frames, subframes);
  ASSERT_EQ(from_processes.size(), from_lanes.size());
  for (int k = 0; k < frames; ++k) {
    ASSERT_EQ(from_processes[k].size(), from_lanes[k].size());
    EXPECT_GT(cv::mean(from_lanes[k])[0], 5.0) << "frame " << k;  // not a black frame
    EXPECT_EQ(cv::norm(from_processes[k], from_lanes[k], cv::NORM_INF), 0.0) << "frame " << k;
  }
}

TEST(RenderProcesses, AWorkerThatDiesIsNamedAtTheNextRetrieve) {
  REQUIRE_FORKABLE();
  const RoadGeometry road = testing::StraightRoad();
  SceneGeometry scene;
  scene.meshes = road.meshes;
  scene.materials.resize(kNumRoadMaterials);
  RenderProcesses::Setup setup;
  setup.camera = testing::TestCamera();
  setup.scene = GlRenderer::Prepare(scene, true);
  setup.appearance = AppearanceFor("day", "clear", 0);
  RenderProcesses workers(setup, 1, 2);
  workers.Submit(0, {testing::Exposure(10.0, 1)}, 0.0, true);
  const cv::Mat linear = workers.Retrieve(0);
  ASSERT_EQ(linear.type(), CV_32F);
  ASSERT_EQ(linear.rows, setup.camera.height);
  EXPECT_GT(cv::mean(linear)[0], 0.01);  // lit road and ground
  // Killed before the request: whether the write still lands in the socket or not, the worker
  // never serves it, and the error names it and its fate.
  ASSERT_EQ(::kill(workers.pid(0), SIGKILL), 0);
  try {
    workers.Submit(0, {testing::Exposure(12.0, 1)}, 0.0, true);
    workers.Retrieve(0);
    ADD_FAILURE() << "a killed worker's frame came back";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("render worker 0"), std::string::npos) << what;
    EXPECT_NE(what.find("killed by signal 9"), std::string::npos) << what;
  }
}

TEST(RenderProcesses, FallBackToTheLanesOnceThisProcessHasAContext) {
  const RoadGeometry road = testing::StraightRoad();
  RendererOptions o = NightTown(0);
  o.time_of_day = "day";
  o.pipelined = false;
  SceneRenderer first(o, road);  // makes this process's OSMesa screen
  const cv::Mat sequential = first.RenderExposure(testing::Exposure(10.0, 1), 0);
  ASSERT_FALSE(RenderProcesses::CanFork());
  o.pipelined = true;
  o.render_processes = 2;
  SceneRenderer second(o, road);
  EXPECT_EQ(second.render_processes(), 0);
  second.SubmitExposure(testing::Exposure(10.0, 1), 0);
  const cv::Mat pipelined = second.RetrieveExposure();
  EXPECT_EQ(cv::norm(pipelined, sequential, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace abslam::sim
