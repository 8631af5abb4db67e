// Timings of slam_solve on one core (kept beside the optimiser benchmarks): two-view
// initialisation per attempt and PnP RANSAC for relocalisation.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>

#include "slam/solve/pnp.h"
#include "slam/solve/two_view.h"

namespace abslam {
namespace {

Eigen::Matrix3d BenchK() {
  Eigen::Matrix3d K;
  K << 500, 0, 319.5, 0, 500, 239.5, 0, 0, 1;
  return K;
}

void BM_ReconstructTwoView(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Matrix3d K = BenchK();
  const Rigid3d cam2_from_cam1(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.1, 1, 0).normalized())),
      Eigen::Vector3d(-0.8, 0.05, 0.15));
  std::vector<Eigen::Vector2d> uv1, uv2;
  while (static_cast<int>(uv1.size()) < n) {
    const Eigen::Vector2d pix(u01(rng) * 639, u01(rng) * 479);
    const Eigen::Vector3d p2 =
        cam2_from_cam1 * (K.inverse() * pix.homogeneous() * (4 + 6 * u01(rng)));
    const Eigen::Vector2d q = (K * p2).hnormalized();
    if (q.x() < 0 || q.y() < 0 || q.x() > 639 || q.y() > 479) continue;
    uv1.push_back(pix + 0.5 * Eigen::Vector2d(gauss(rng), gauss(rng)));
    uv2.push_back(u01(rng) < 0.1
                      ? Eigen::Vector2d(u01(rng) * 639, u01(rng) * 479)
                      : Eigen::Vector2d(q + 0.5 * Eigen::Vector2d(gauss(rng), gauss(rng))));
  }
  bool ok = false;
  for (auto _ : state) {
    const auto r = ReconstructTwoView(K, uv1, uv2);
    ok = r.has_value();
    benchmark::DoNotOptimize(r);
  }
  state.counters["ok"] = ok;
}
BENCHMARK(BM_ReconstructTwoView)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_SolvePnpRansac(benchmark::State& state) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Matrix3d K = BenchK();
  std::vector<Eigen::Vector3d> pw;
  std::vector<Eigen::Vector2d> uv;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d pix(u01(rng) * 639, u01(rng) * 479);
    pw.push_back(K.inverse() * pix.homogeneous() * (3 + 7 * u01(rng)));
    uv.push_back(u01(rng) < 0.5
                     ? Eigen::Vector2d(u01(rng) * 639, u01(rng) * 479)
                     : Eigen::Vector2d(pix + 0.7 * Eigen::Vector2d(gauss(rng), gauss(rng))));
  }
  for (auto _ : state) benchmark::DoNotOptimize(SolvePnpRansac(K, pw, uv));
}
BENCHMARK(BM_SolvePnpRansac)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abslam
