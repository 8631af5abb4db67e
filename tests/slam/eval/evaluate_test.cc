// EvaluateTrajectories: exact recovery, invariances, hand-computed ATE/RPE, completion, errors,
// JSON.
#include "slam/eval/evaluate.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "slam/util/error.h"
#include "tests/slam/eval/test_util.h"

namespace abslam::eval {
namespace {

using testing::RandomSim3;
using testing::RandomTrajectory;
using testing::Transformed;

Trajectory Noisy(const Trajectory& in, std::mt19937& rng, double sigma_m, double sigma_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  Trajectory out;
  out.name = "est";
  for (size_t i = 0; i < in.size(); ++i) {
    Rigid3d p = in.world_from_cam[i];
    p.translation += sigma_m * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Eigen::Vector3d w = sigma_rad * Eigen::Vector3d(n(rng), n(rng), n(rng));
    p.rotation =
        (p.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()))).normalized();
    out.Add(in.timestamps_s[i], p);
  }
  return out;
}

Trajectory Line(const std::vector<Eigen::Vector3d>& positions, const std::string& name) {
  Trajectory t;
  t.name = name;
  for (size_t i = 0; i < positions.size(); ++i)
    t.Add(static_cast<double>(i), Rigid3d(Eigen::Quaterniond::Identity(), positions[i]));
  return t;
}

TEST(Evaluate, NoiseFreeRandomSim3CopiesRecoveredExactly) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Trajectory gt = RandomTrajectory(rng, 120);
    const Sim3d est_from_gt = RandomSim3(rng);
    const Trajectory est = Transformed(gt, est_from_gt, "est");
    const EvalResult r = EvaluateTrajectories(gt, est);
    EXPECT_EQ(r.n_pairs, 120u);
    EXPECT_LT(r.ate.rmse, 1e-9);
    EXPECT_LT(r.ate.max, 1e-9);
    EXPECT_NEAR(r.scale, 1.0 / est_from_gt.scale, 1e-12 / est_from_gt.scale);
    EXPECT_LT(r.rpe_trans.max, 1e-9);
    EXPECT_LT(r.rpe_rot_deg.max, 1e-7);
    EXPECT_EQ(r.rpe_trans.count, 119u);
    EXPECT_DOUBLE_EQ(r.completion, 1.0);
  }
}

TEST(Evaluate, AteAndRpeInvariantUnderSim3OfEstimate) {
  std::mt19937 rng(12);
  const Trajectory gt = RandomTrajectory(rng, 200);
  const Trajectory est = Noisy(gt, rng, 0.3, 0.01);
  const EvalResult base = EvaluateTrajectories(gt, est);
  ASSERT_GT(base.ate.rmse, 0.1);
  for (int trial = 0; trial < 10; ++trial) {
    const Sim3d s = RandomSim3(rng);
    const EvalResult moved = EvaluateTrajectories(gt, Transformed(est, s, "moved"));
    EXPECT_NEAR(moved.ate.rmse, base.ate.rmse, 1e-9 * base.ate.rmse);
    EXPECT_NEAR(moved.ate.median, base.ate.median, 1e-9 * base.ate.median);
    EXPECT_NEAR(moved.rpe_trans.rmse, base.rpe_trans.rmse, 1e-9 * base.rpe_trans.rmse);
    EXPECT_NEAR(moved.rpe_rot_deg.rmse, base.rpe_rot_deg.rmse, 1e-9 * base.rpe_rot_deg.rmse);
    EXPECT_NEAR(moved.scale, base.scale / s.scale, 1e-9 * moved.scale);
  }
}

TEST(Evaluate, ScalingGroundTruthScalesAte) {
  std::mt19937 rng(13);
  const Trajectory gt = RandomTrajectory(rng, 150);
  const Trajectory est = Noisy(gt, rng, 0.2, 0.01);
  const EvalResult base = EvaluateTrajectories(gt, est);
  for (double k : {0.01, 3.0, 250.0}) {
    const EvalResult r = EvaluateTrajectories(
        Transformed(gt, Sim3d(k, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()), "gt_k"),
        est);
    EXPECT_NEAR(r.ate.rmse, k * base.ate.rmse, 1e-9 * k * base.ate.rmse);
    EXPECT_NEAR(r.ate.max, k * base.ate.max, 1e-9 * k * base.ate.max);
    EXPECT_NEAR(r.path_length_m, k * base.path_length_m, 1e-9 * k * base.path_length_m);
    EXPECT_NEAR(r.ate_pct, base.ate_pct, 1e-9 * base.ate_pct);
    EXPECT_NEAR(r.rpe_trans.rmse, k * base.rpe_trans.rmse, 1e-9 * k * base.rpe_trans.rmse);
    EXPECT_NEAR(r.rpe_rot_deg.rmse, base.rpe_rot_deg.rmse, 1e-9 * base.rpe_rot_deg.rmse);
  }
}

TEST(Evaluate, RpeOfExactAndRigidlyMovedCopyIsZero) {
  std::mt19937 rng(14);
  const Trajectory gt = RandomTrajectory(rng, 100);
  EvalOptions none;
  none.align = AlignMode::kNone;
  const Sim3d rigid(1.0, testing::RandomRotation(rng), Eigen::Vector3d(5, -7, 2));
  for (const EvalOptions& o : {EvalOptions{}, none}) {
    for (const Trajectory& est : {gt, Transformed(gt, rigid, "rigid")}) {
      const EvalResult r = EvaluateTrajectories(gt, est, o);
      EXPECT_LT(r.rpe_trans.max, 1e-9);
      EXPECT_LT(r.rpe_rot_deg.max, 1e-7);
    }
  }
  // Without alignment the rigidly moved copy has a large ATE, with se3 none.
  EXPECT_GT(EvaluateTrajectories(gt, Transformed(gt, rigid, "r"), none).ate.rmse, 1.0);
  EvalOptions se3;
  se3.align = AlignMode::kSe3;
  const EvalResult r = EvaluateTrajectories(gt, Transformed(gt, rigid, "r"), se3);
  EXPECT_LT(r.ate.rmse, 1e-9);
  EXPECT_EQ(r.scale, 1.0);
}

TEST(Evaluate, EvalMdRpeExampleWithoutAlignment) {
  Trajectory gt = Line({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "gt");
  Trajectory est;
  est.name = "est";
  const Eigen::Quaterniond rz90(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  est.Add(0.0, Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0)));
  est.Add(1.0, Rigid3d(rz90, Eigen::Vector3d(1, 0.5, 0)));
  est.Add(2.0, Rigid3d(rz90, Eigen::Vector3d(1, 2, 0)));
  EvalOptions o;
  o.align = AlignMode::kNone;
  const EvalResult r = EvaluateTrajectories(gt, est, o);
  ASSERT_EQ(r.rpe_trans_errors_m.size(), 2u);
  EXPECT_NEAR(r.rpe_trans_errors_m[0], 0.5, 1e-12);
  EXPECT_NEAR(r.rpe_trans_errors_m[1], 0.5, 1e-12);
  EXPECT_NEAR(r.rpe_rot_errors_deg[0], 90.0, 1e-9);
  EXPECT_NEAR(r.rpe_rot_errors_deg[1], 0.0, 1e-9);
  // ATE: errors 0, 0.5, sqrt(5).
  EXPECT_NEAR(r.ate.rmse, std::sqrt((0.25 + 5.0) / 3.0), 1e-12);
  EXPECT_NEAR(r.ate.median, 0.5, 1e-12);
}

TEST(Evaluate, AteStatisticsHandComputed) {
  // GT on the x axis; estimate offset by known amounts, no alignment: errors 1, 2, 0, 3.
  const Trajectory gt = Line({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, "gt");
  const Trajectory est = Line({{0, 1, 0}, {1, 0, 2}, {2, 0, 0}, {3, -3, 0}}, "est");
  EvalOptions o;
  o.align = AlignMode::kNone;
  const EvalResult r = EvaluateTrajectories(gt, est, o);
  EXPECT_DOUBLE_EQ(r.ate.rmse, std::sqrt(14.0 / 4.0));
  EXPECT_DOUBLE_EQ(r.ate.mean, 1.5);
  EXPECT_DOUBLE_EQ(r.ate.median, 1.5);
  EXPECT_DOUBLE_EQ(r.ate.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(r.ate.min, 0.0);
  EXPECT_DOUBLE_EQ(r.ate.max, 3.0);
  EXPECT_DOUBLE_EQ(r.path_length_m, 3.0);
  EXPECT_DOUBLE_EQ(r.ate_pct, 100.0 * std::sqrt(3.5) / 3.0);
  // RPE translation with delta 1 frame, identity rotations: |d_est - d_gt| per step.
  // est steps (1,-1,2), (1,0,-2), (1,-3,0) vs gt (1,0,0): errors sqrt5, 2, 3.
  EXPECT_DOUBLE_EQ(r.rpe_trans_errors_m[0], std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(r.rpe_trans_errors_m[1], 2.0);
  EXPECT_DOUBLE_EQ(r.rpe_trans_errors_m[2], 3.0);
}

TEST(Evaluate, Sim3ScaleOnHandCase) {
  // Estimate = GT / 4 shifted: sim3 gives scale 4 and zero ATE; se3 does not.
  std::vector<Eigen::Vector3d> g = {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 2}}, e;
  for (const auto& p : g) e.push_back(0.25 * p + Eigen::Vector3d(1, 1, 1));
  const EvalResult r = EvaluateTrajectories(Line(g, "gt"), Line(e, "est"));
  EXPECT_NEAR(r.scale, 4.0, 1e-12);
  EXPECT_LT(r.ate.rmse, 1e-12);
  EvalOptions se3;
  se3.align = AlignMode::kSe3;
  EXPECT_GT(EvaluateTrajectories(Line(g, "gt"), Line(e, "est"), se3).ate.rmse, 1.0);
}

TEST(Evaluate, Sim3HandComputedStretchedSquare) {
  // GT (+-1, 0), (0, +-1); estimate stretched to (+-2, 0). Umeyama by hand: cov = diag(1, .5, 0),
  // sigma_x^2 = 2.5, R = I, t = 0, c = 1.5 / 2.5 = 0.6 (applied to the estimate). Aligned
  // estimate (+-1.2, 0), (0, +-.6): errors .2, .2, .4, .4.
  const Trajectory gt = Line({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, "gt");
  const Trajectory est = Line({{2, 0, 0}, {-2, 0, 0}, {0, 1, 0}, {0, -1, 0}}, "est");
  const EvalResult r = EvaluateTrajectories(gt, est);
  EXPECT_NEAR(r.scale, 0.6, 1e-15);
  EXPECT_NEAR(r.ate.rmse, std::sqrt(0.1), 1e-15);
  EXPECT_NEAR(r.ate.mean, 0.3, 1e-15);
  EXPECT_NEAR(r.ate.median, 0.3, 1e-15);
  EXPECT_NEAR(r.ate.std, 0.1, 1e-15);
  EXPECT_NEAR(r.ate.min, 0.2, 1e-15);
  EXPECT_NEAR(r.ate.max, 0.4, 1e-15);
  // RPE on the aligned estimate: steps (-2.4, 0), (1.2, .6), (0, -1.2) against (-2, 0), (1, 1),
  // (0, -2): errors .4, sqrt(.2), .8.
  ASSERT_EQ(r.rpe_trans_errors_m.size(), 3u);
  EXPECT_NEAR(r.rpe_trans_errors_m[0], 0.4, 1e-15);
  EXPECT_NEAR(r.rpe_trans_errors_m[1], std::sqrt(0.2), 1e-15);
  EXPECT_NEAR(r.rpe_trans_errors_m[2], 0.8, 1e-15);
  EXPECT_NEAR(r.rpe_trans.rmse, std::sqrt((0.16 + 0.2 + 0.64) / 3.0), 1e-15);
  // se3: c = 1, nothing moves: errors 1, 1, 0, 0.
  EvalOptions se3;
  se3.align = AlignMode::kSe3;
  const EvalResult s = EvaluateTrajectories(gt, est, se3);
  EXPECT_NEAR(s.ate.rmse, std::sqrt(0.5), 1e-15);
  EXPECT_EQ(s.scale, 1.0);
}

TEST(Evaluate, RpeInMetresOnAlignedEstimate) {
  // GT every 0.5 m along x; estimate at half scale. With sim3 the aligned estimate steps are
  // 0.5 m, so delta 1 m selects indices 2, 4, 6; with no alignment steps are 0.25 m: 4 only... 8.
  std::vector<Eigen::Vector3d> g, e;
  for (int i = 0; i < 9; ++i) {
    g.emplace_back(0.5 * i, 0.1 * (i % 2), 0.0);
    e.push_back(0.5 * g.back());
  }
  EvalOptions o;
  o.delta = 1.0;
  o.delta_unit = DeltaUnit::kMetres;
  const EvalResult r = EvaluateTrajectories(Line(g, "gt"), Line(e, "est"), o);
  EXPECT_NEAR(r.scale, 2.0, 1e-12);
  ASSERT_EQ(r.rpe_pairs.size(), 3u);  // steps sqrt(0.26) > 0.5: records at 2, 4, 6, 8
  EXPECT_EQ(r.rpe_pairs[0], std::make_pair(size_t{2}, size_t{4}));
  EXPECT_EQ(r.rpe_pairs[2], std::make_pair(size_t{6}, size_t{8}));
  EXPECT_LT(r.rpe_trans.max, 1e-12);
  o.align = AlignMode::kNone;  // steps ~0.255 m: records at 4 and 8
  const EvalResult n = EvaluateTrajectories(Line(g, "gt"), Line(e, "est"), o);
  ASSERT_EQ(n.rpe_pairs.size(), 1u);
  EXPECT_EQ(n.rpe_pairs[0], std::make_pair(size_t{4}, size_t{8}));
  EXPECT_NEAR(n.rpe_trans_errors_m[0], 1.0, 1e-12);  // est moved 1 m, GT 2 m
  // delta longer than the path: no pairs, stats empty, JSON nulls.
  o.delta = 100.0;
  const EvalResult none = EvaluateTrajectories(Line(g, "gt"), Line(e, "est"), o);
  EXPECT_EQ(none.rpe_trans.count, 0u);
  const nlohmann::json j = nlohmann::json::parse(ToJson(none));
  EXPECT_TRUE(j["rpe_trans"]["rmse"].is_null());
}

TEST(Evaluate, FivePercentDroppedGivesCompletion095) {
  std::mt19937 rng(15);
  const Trajectory gt = RandomTrajectory(rng, 200);
  Trajectory est;
  est.name = "est";
  for (size_t i = 0; i < gt.size(); ++i) {
    if (i % 20 == 7) continue;  // 10 of 200 frames lost
    est.Add(gt.timestamps_s[i] + 0.003, gt.world_from_cam[i]);
  }
  const EvalResult r = EvaluateTrajectories(gt, est);
  EXPECT_EQ(r.n_pairs, 190u);
  EXPECT_DOUBLE_EQ(r.completion, 0.95);
  ASSERT_EQ(r.unmatched_gt_index.size(), 10u);
  EXPECT_EQ(r.unmatched_gt_index[0], 7u);
  EXPECT_LT(r.ate.rmse, 1e-9);
}

std::string EvalError(const Trajectory& gt, const Trajectory& est) {
  try {
    EvaluateTrajectories(gt, est);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Evaluate, BadInputSaysWhatIsMissing) {
  const Trajectory gt = Line({{0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {3, 0, 1}}, "GT.txt");
  Trajectory empty;
  empty.name = "EST.txt";
  EXPECT_NE(EvalError(gt, empty).find("EST.txt: no poses"), std::string::npos);
  EXPECT_NE(EvalError(empty, gt).find("no poses"), std::string::npos);
  Trajectory late = gt;
  late.name = "late.txt";
  for (double& t : late.timestamps_s) t += 1000.0;
  EXPECT_NE(EvalError(gt, late).find("no overlapping timestamps"), std::string::npos);
  Trajectory two = Line({{0, 0, 0}, {1, 0, 0}}, "two.txt");
  const std::string e = EvalError(gt, two);
  EXPECT_NE(e.find("only 2 matched"), std::string::npos) << e;
  EXPECT_NE(e.find("at least 3"), std::string::npos) << e;
}

TEST(Evaluate, JsonHasExactlyTheSpecKeysInOrder) {
  std::mt19937 rng(16);
  const Trajectory gt = RandomTrajectory(rng, 50);
  const EvalResult r = EvaluateTrajectories(gt, Noisy(gt, rng, 0.1, 0.01));
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(ToJson(r));
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  const std::vector<std::string> expected = {"n_gt",       "n_est",   "n_pairs",   "n_frames",
                                             "completion", "align",   "scale",     "path_length_m",
                                             "ate",        "ate_pct", "rpe_trans", "rpe_rot_deg"};
  EXPECT_EQ(keys, expected);
  for (const char* s : {"ate", "rpe_trans", "rpe_rot_deg"}) {
    std::vector<std::string> sub;
    for (const auto& [k, v] : j[s].items()) sub.push_back(k);
    EXPECT_EQ(sub, (std::vector<std::string>{"rmse", "mean", "median", "std", "min", "max"}));
  }
  EXPECT_EQ(j["align"], "sim3");
  EXPECT_EQ(j["n_gt"], 50);
  EXPECT_EQ(j["n_frames"], 50);
  EXPECT_EQ(j["ate"]["rmse"].get<double>(), r.ate.rmse);  // shortest round-trip formatting
  EXPECT_EQ(j["scale"].get<double>(), r.scale);
  EXPECT_NE(FormatTable(r).find("ATE [m]"), std::string::npos);
}

TEST(Evaluate, OptionsCheck) {
  EvalOptions o;
  o.max_diff_s = -1;
  EXPECT_THROW(o.Check(), InputError);
  o = EvalOptions{};
  o.delta = 2.5;
  EXPECT_THROW(o.Check(), InputError);
  o.delta_unit = DeltaUnit::kMetres;
  EXPECT_NO_THROW(o.Check());
}

}  // namespace
}  // namespace abslam::eval
