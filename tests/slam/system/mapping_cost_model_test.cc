// The deterministic runner's busy-mapper model: the charge follows the work counts, charges of
// keyframes that arrive while mapping is busy queue up, and bad unit costs are refused.
#include "slam/system/mapping_cost_model.h"

#include <gtest/gtest.h>

#include "slam/util/error.h"

namespace abslam {
namespace {

constexpr int64_t kSecond = 1000000000;

MappingStats Work(long fuse_candidates, long ba_observation_iterations) {
  MappingStats w;
  w.fuse_candidates = fuse_candidates;
  w.ba_observation_iterations = ba_observation_iterations;
  return w;
}

TEST(MappingCostModel, CostIsLinearInTheWork) {
  MappingCostOptions o;
  o.fixed_s = 0.01;
  o.fuse_candidate_us = 2.0;
  o.ba_observation_us = 0.5;
  const MappingCostModel model(o);
  EXPECT_DOUBLE_EQ(model.Cost(Work(0, 0)), 0.01);
  // 0.01 s + 10000 candidates x 2 us + 100000 observation-iterations x 0.5 us.
  EXPECT_NEAR(model.Cost(Work(10000, 100000)), 0.08, 1e-12);
  EXPECT_GT(model.Cost(Work(10000, 200000)), model.Cost(Work(10000, 100000)));
}

TEST(MappingCostModel, IdleOnceTheCameraClockPassesTheCharge) {
  MappingCostOptions o;
  o.fixed_s = 0.0;
  o.fuse_candidate_us = 0.0;
  o.ba_observation_us = 1.0;
  MappingCostModel model(o);
  EXPECT_TRUE(model.Idle(0));             // nothing mapped yet
  model.Charge(kSecond, Work(0, 50000));  // 50 ms of mapping from t = 1 s
  EXPECT_FALSE(model.Idle(kSecond));
  EXPECT_FALSE(model.Idle(kSecond + kSecond / 25));  // a 25 Hz frame later: still busy
  EXPECT_TRUE(model.Idle(kSecond + kSecond / 20));
}

TEST(MappingCostModel, ChargesWhileBusyQueueUp) {
  MappingCostOptions o;
  o.fixed_s = 0.0;
  o.fuse_candidate_us = 0.0;
  o.ba_observation_us = 1.0;
  MappingCostModel model(o);
  model.Charge(0, Work(0, 100000));  // busy until 0.1 s
  model.Charge(0, Work(0, 100000));  // handed over while busy: queues, until 0.2 s
  EXPECT_EQ(model.busy_until_ns(), kSecond / 5);
  model.Charge(kSecond, Work(0, 100000));  // idle in between: from 1 s
  EXPECT_EQ(model.busy_until_ns(), kSecond + kSecond / 10);
}

TEST(MappingCostModel, RefusesNegativeCosts) {
  MappingCostOptions o;
  o.ba_observation_us = -1.0;
  EXPECT_THROW(MappingCostModel{o}, InputError);
  o = {};
  o.fixed_s = -0.1;
  EXPECT_THROW(MappingCostModel{o}, InputError);
}

}  // namespace
}  // namespace abslam
