// Local BA's divergence check (slam/mapping/local_mapper.h): five keyframes 1 m apart on a line;
// a solution that moves one by less than 10 spacings is kept, by more is refused, and the map's
// origin (held fixed by the BA) is not judged.
#include <gtest/gtest.h>

#include "slam/mapping/local_mapper.h"
#include "tests/slam/mapping/mapping_test_util.h"

namespace abslam {
namespace {

using mapping_test::MakeKeyFrame;

Rigid3d CamAt(const Eigen::Vector3d& center) {
  return Rigid3d(Eigen::Quaterniond::Identity(), -center);  // identity rotation: t = -c
}

TEST(LocalBaGuard, RefusesASolutionThatMovesAKeyFrameByMoreThanTenSpacings) {
  Map map(0);
  std::vector<KeyFrame*> local;
  std::mt19937 rng(1);
  cv::Mat desc;
  cv::vconcat(mapping_test::RandomDescriptor(&rng), mapping_test::RandomDescriptor(&rng), desc);
  for (int i = 0; i < 5; ++i) {
    local.push_back(MakeKeyFrame(&map, i + 1, CamAt(Eigen::Vector3d(i, 0, 0)),
                                 {{100, 100}, {200, 200}}, desc));
  }
  std::vector<Rigid3d> solved;
  for (const KeyFrame* k : local) solved.push_back(k->cam_from_world());
  EXPECT_FALSE(LocalBaDiverged(local, solved, nullptr, 5));

  solved[3] = CamAt(Eigen::Vector3d(3, 9.5, 0));  // 9.5 spacings
  EXPECT_FALSE(LocalBaDiverged(local, solved, nullptr, 5));
  solved[3] = CamAt(Eigen::Vector3d(3, 10.5, 0));  // 10.5 spacings
  EXPECT_TRUE(LocalBaDiverged(local, solved, nullptr, 5));
  EXPECT_FALSE(LocalBaDiverged(local, solved, local[3], 5));  // the origin is not judged

  // Scale-free: the same figures at a 100 times smaller map.
  std::vector<KeyFrame*> small;
  for (int i = 0; i < 5; ++i) {
    small.push_back(MakeKeyFrame(&map, i + 10, CamAt(Eigen::Vector3d(0.01 * i, 0, 0)),
                                 {{100, 100}, {200, 200}}, desc));
  }
  std::vector<Rigid3d> small_solved;
  for (const KeyFrame* k : small) small_solved.push_back(k->cam_from_world());
  small_solved[1] = CamAt(Eigen::Vector3d(0.01, 0.105, 0));
  EXPECT_TRUE(LocalBaDiverged(small, small_solved, nullptr, 14));
  small_solved[1] = CamAt(Eigen::Vector3d(0.01, 0.095, 0));
  EXPECT_FALSE(LocalBaDiverged(small, small_solved, nullptr, 14));
}

}  // namespace
}  // namespace abslam
