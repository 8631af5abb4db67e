// A look-alike place far along a straight route: the first 25 m of the corridor stand again,
// point for point and descriptor for descriptor, 40 m further on (the synthetic form of
// repeated facades or tiled road). Recognition, the Sim(3) and the projection check all pass
// there; only the size of the correction gives the look-alike away, since it would move the
// camera by the whole path travelled (docs/loop-closing.md).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/slam/loop/corridor.h"

namespace abslam::loop {
namespace {

constexpr double kRepeatM = 40.0;  // the copy's offset along the route

testing_world::World MakeRepeatingCorridor() {
  testing_world::World world = testing_world::MakeWorld(21, 4000, 40.0);
  const size_t n = world.points.size();
  for (size_t i = 0; i < n; ++i) {
    if (world.points[i].z() > 20.0) continue;
    world.points.push_back(world.points[i] + Eigen::Vector3d(0, 0, kRepeatM));
    world.descriptors.push_back(world.descriptors[i].clone());
  }
  return world;
}

// Straight ahead at 0.5 m per frame with a small sideways weave (for parallax), no yaw, so the
// copy is seen exactly as the original was.
Rigid3d StraightPose(int k) {
  const Eigen::Vector3d c(0.6 * std::sin(0.05 * k), 0.0, 0.5 * k);
  return Rigid3d(Eigen::Matrix3d::Identity(), c).Inverse();
}

std::vector<LoopEvent> LoopsAlongTheRoute(const LoopCloserOptions& options_in) {
  LoopCloserOptions options = options_in;
  options.min_map_keyframes = 3;  // mapping culls most keyframes of this redundant world
  const testing_world::World world = MakeRepeatingCorridor();
  Atlas atlas;
  LoopCloser closer(options);
  // From the start to 15 m into the copy.
  testing_corridor::BuildMap(world, StraightPose, &atlas, 0, int(2 * (kRepeatM + 15)), 3, &closer);
  return closer.loops();
}

TEST(LoopLookAlike, ACorrectionAsLongAsThePathIsRejected) {
  EXPECT_TRUE(LoopsAlongTheRoute(LoopCloserOptions{}).empty());
}

TEST(LoopLookAlike, WithoutTheDriftBoundTheLookAlikeCloses) {
  // The control: the same route closes a false loop when any correction is allowed, so the
  // test above rejects by the bound and not for want of a detection.
  LoopCloserOptions loose;
  loose.max_correction = 1.0;
  const std::vector<LoopEvent> loops = LoopsAlongTheRoute(loose);
  ASSERT_FALSE(loops.empty());
  EXPECT_LT(loops.front().matched_keyframe, loops.front().keyframe);
}

}  // namespace
}  // namespace abslam::loop
