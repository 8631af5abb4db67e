// Per-frame tracking time on the real KITTI clip (1226x370, 2000 features), ORB and AB modes:
// each iteration tracks the next frame; image loading and local mapping are excluded from the
// timing (PauseTiming), as track_ms excludes them. Run on one core: taskset -c 0.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "slam/io/sequence.h"
#include "slam/mapping/local_mapper.h"
#include "slam/system/system.h"
#include "slam/tracking/tracker.h"

namespace abslam {
namespace {

const std::filesystem::path kClip = ABSLAM_SOURCE_DIR "/../shared/data/real/kitti-07-first160";

void BM_TrackKitti(benchmark::State& state) {
  const bool ab = state.range(0) != 0;
  const Sequence seq = OpenSequence(kClip);
  SystemOptions options = MakeSystemOptions(seq, nullptr, ab);
  Atlas atlas;
  Tracker tracker(
      options.tracking, seq.camera, &atlas, [] { return true; }, [] {});
  LocalMapper mapper(options.mapping);
  size_t next = 0;
  double extract_ms = 0;
  int frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (next == seq.frames.size()) next = 0;  // wraps: the timestamps jump back, a new map starts
    const std::optional<cv::Mat> image = LoadImage(seq.frames[next]);
    const int64_t t =
        seq.frames[next].timestamp_ns + int64_t(frames / seq.frames.size()) * 1000000000000LL;
    ++next;
    state.ResumeTiming();
    const TrackOutput out = tracker.Track(*image, t);
    state.PauseTiming();
    extract_ms += out.extract_ms;
    ++frames;
    for (KeyFrame* kf : out.new_keyframes) mapper.ProcessKeyFrame(kf);
    state.ResumeTiming();
  }
  state.counters["extract_ms"] = extract_ms / std::max(1, frames);
}
BENCHMARK(BM_TrackKitti)->Arg(0)->Arg(1)->Iterations(150)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abslam

BENCHMARK_MAIN();
