// Timings of the optimisers on one core: pose-only optimisation per frame and a local BA of
// 10 variable keyframes (+2 fixed) x 3000 points x 15000 observations, 10 LM iterations.
#include <benchmark/benchmark.h>

#include <random>

#include "slam/optimize/bundle_adjuster.h"
#include "slam/optimize/pose_optimizer.h"
#include "tests/slam/optimize/optimize_test_util.h"

namespace abslam {
namespace {

using testing_util::TestCamera;

std::vector<PoseObservation> MakePoseObservations(const Rigid3d& cam_from_world, int n,
                                                  uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const PinholeCamera cam = TestCamera();
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  std::vector<PoseObservation> obs(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d uv(u01(rng) * 639, u01(rng) * 479);
    obs[i].p_in_world = world_from_cam * (cam.Unproject(uv) * (3.0 + 10.0 * u01(rng)));
    const double scale = std::pow(1.2, static_cast<int>(rng() % 4));
    obs[i].inv_sigma2 = 1.0 / (scale * scale);
    obs[i].uv = uv + 0.7 * scale * Eigen::Vector2d(gauss(rng), gauss(rng));
    if (i % 10 == 0) obs[i].uv += Eigen::Vector2d(25, -18);  // 10% outliers
  }
  return obs;
}

void BM_OptimizePose(benchmark::State& state) {
  const Rigid3d truth(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.1, 1.0, -0.2).normalized())),
      Eigen::Vector3d(0.5, -0.2, 1.0));
  const auto obs = MakePoseObservations(truth, static_cast<int>(state.range(0)), 1);
  const Rigid3d start(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY())) * truth.rotation,
      truth.translation + Eigen::Vector3d(0.03, -0.02, 0.05));
  int inliers = 0;
  for (auto _ : state) {
    const PoseOptimizerResult r = OptimizePose(TestCamera(), start, obs);
    inliers = r.num_inliers;
    benchmark::DoNotOptimize(r.cam_from_world);
  }
  state.counters["inliers"] = inliers;
}
BENCHMARK(BM_OptimizePose)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

// Local-BA shaped problem: poses along a 0.25 m-spaced path, each point seen by 5 consecutive
// keyframes, the first two keyframes fixed (the "other observers" of ORB-SLAM's local BA).
BaProblem MakeLocalBa(int num_variable, int num_fixed, int num_points, int obs_per_point,
                      double point_noise_m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const PinholeCamera cam = TestCamera();
  const int num_poses = num_variable + num_fixed;
  BaProblem p;
  std::vector<Rigid3d> truth;
  for (int i = 0; i < num_poses; ++i) {
    const Rigid3d world_from_cam(
        Eigen::Quaterniond(Eigen::AngleAxisd(0.03 * i, Eigen::Vector3d::UnitY())),
        Eigen::Vector3d(0.25 * i, 0.0, 0.1 * i));
    truth.push_back(world_from_cam.Inverse());
    p.poses.push_back({truth.back(), i < num_fixed});
  }
  while (static_cast<int>(p.points.size()) < num_points) {
    const int first =
        static_cast<int>(rng() % static_cast<uint64_t>(num_poses - obs_per_point + 1));
    const int mid = first + obs_per_point / 2;
    const Eigen::Vector2d uv(40 + u01(rng) * 560, 40 + u01(rng) * 400);
    const Eigen::Vector3d p_world =
        truth[mid].Inverse() * (cam.Unproject(uv) * (5.0 + 15.0 * u01(rng)));
    std::vector<BaProblem::Observation> obs;
    for (int k = first; k < first + obs_per_point; ++k) {
      const Eigen::Vector3d pc = truth[k] * p_world;
      if (pc.z() < 0.5 || !cam.InImage(cam.ProjectUnchecked(pc))) break;
      const double scale = std::pow(1.2, static_cast<int>(rng() % 4));
      obs.push_back(
          {k, static_cast<int>(p.points.size()),
           cam.ProjectUnchecked(pc) + 0.7 * scale * Eigen::Vector2d(gauss(rng), gauss(rng)),
           1.0 / (scale * scale)});
    }
    if (static_cast<int>(obs.size()) != obs_per_point) continue;
    p.points.push_back(
        {p_world + point_noise_m * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)), false});
    p.observations.insert(p.observations.end(), obs.begin(), obs.end());
  }
  for (int i = num_fixed; i < num_poses; ++i) {
    auto& T = p.poses[i].cam_from_world;
    T = Rigid3d(
        Eigen::Quaterniond(Eigen::AngleAxisd(0.003, Eigen::Vector3d(1, 1, 0).normalized())) *
            T.rotation,
        T.translation + Eigen::Vector3d(0.01, -0.01, 0.02));
  }
  return p;
}

void BM_LocalBundleAdjustment(benchmark::State& state) {
  // Args: points, dense_schur_max_poses (0: SPARSE_SCHUR), initial point noise in cm.
  const BaProblem initial =
      MakeLocalBa(10, 2, static_cast<int>(state.range(0)), 5, 0.01 * state.range(2), 2);
  BaOptions o;
  o.max_iterations = 10;
  o.dense_schur_max_poses = static_cast<int>(state.range(1));  // 0: SPARSE_SCHUR
  BaSummary s;
  for (auto _ : state) {
    state.PauseTiming();
    BaProblem p = initial;
    state.ResumeTiming();
    s = SolveBundleAdjustment(TestCamera(), &p, o);
  }
  state.counters["observations"] = static_cast<double>(initial.observations.size());
  state.counters["iterations"] = s.iterations;
  state.counters["cost_ratio"] = s.final_cost / s.initial_cost;
}
BENCHMARK(BM_LocalBundleAdjustment)
    ->Args({3000, 60, 5})
    ->Args({3000, 0, 5})
    ->Args({3000, 60, 50})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abslam

BENCHMARK_MAIN();
